"""The closed loops as SSP 1.0 packages (docs/ssp.md): the systems and parameter sets
(``systems``), the writer the build calls (``write``), the reader that checks a package before any
simulation (``read``) and a master that runs a package's SSD (``run``)."""
