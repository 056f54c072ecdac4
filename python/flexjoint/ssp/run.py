"""Runs an SSP package's system: components, connections and parameter set from the SSD, nothing
hard-wired (docs/ssp.md). Fixed step h, samples at t_k = k·h.

Coupling schemes (docs/model.md §3):

- ``gauss-seidel`` (this project's master, OMSimulator): at t_k the outputs that depend on no input
  are read, then the components with direct feedthrough get their inputs and are read in
  dependency order, then the rest get their inputs; then every FMU steps t_k → t_k + h.
- ``jacobi`` (libcosim, Ecos): connections are propagated once at t_0 (Gauss-Seidel, as those
  tools' initialization does); after that every FMU steps with the inputs it was given, then all
  outputs are read and all inputs set: a direct-feedthrough output seen at t_k was computed from
  the inputs of t_(k−1) (τ_m lags one step).
- ``jacobi-zero`` (fmpy's ``simulate_ssp``): as ``jacobi``, but the connections start at 0 instead
  of being propagated at t_0 (the plant's first step gets τ_m = 0).
"""

from __future__ import annotations

import shutil
import tempfile
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .fmu_info import SspError
from .read import Package, read_package

COUPLINGS = ("gauss-seidel", "jacobi", "jacobi-zero")


@dataclass
class Result:
    """Samples at t_k of every connected output, as ``"component.variable"`` columns."""

    t: np.ndarray
    columns: dict[str, np.ndarray]
    parameter_set: str
    coupling: str
    h: float

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]


def _order(package: Package) -> list[str]:
    """Components with direct feedthrough in an order where each one's sources come first."""
    fmus = {n: c.fmu for n, c in package.components.items()}
    feeds = {n for n, f in fmus.items() if _feedthrough(f)}
    sources = {n: {c.start[0] for c in package.connections if c.end[0] == n} for n in feeds}
    order: list[str] = []
    while len(order) < len(feeds):
        ready = [n for n in sorted(feeds - set(order)) if not (sources[n] & feeds) - set(order)]
        if not ready:
            raise SspError(f"{package.path}: an algebraic loop among {sorted(feeds - set(order))}")
        order.extend(ready)
    return order


def _feedthrough(fmu) -> bool:
    return bool(fmu.feedthrough)


def simulate(
    package: str | Path | Package,
    parameter_set: str | None = None,
    coupling: str = "gauss-seidel",
    h: float | None = None,
    stop_time: float | None = None,
    engine: str | None = None,
) -> Result:
    """Runs ``package`` with the named parameter set (default: the one the SSD binds), over the
    stop time and step the set was made for unless given.

    Gauss-Seidel runs through the project's master, cosim.GaussSeidel, with the wiring read from
    the SSD (loop.py; ``engine`` "native" or "python" as there). ``engine="generic"``, and the
    Jacobi schemes, step every component of the SSD here instead."""
    from fmpy import extract
    from fmpy.fmi2 import FMU2Slave

    if coupling not in COUPLINGS:
        raise SspError(f"coupling {coupling!r}: one of {', '.join(COUPLINGS)}")
    pkg = package if isinstance(package, Package) else read_package(package)
    name = parameter_set or pkg.default_set
    values = pkg.parameter_set(name)
    # The set's own experiment (its annotation), else the package's DefaultExperiment.
    set_stop, set_h = pkg.experiments.get(name, (None, None)) if name else (None, None)
    h = h or set_h or pkg.step_size or 1e-3
    stop = stop_time if stop_time is not None else (set_stop or pkg.stop_time or 1.0)
    n = int(round((stop - pkg.start_time) / h))
    t0 = pkg.start_time
    if engine not in (None, "native", "python", "auto", "generic"):
        raise SspError(f"engine {engine!r}: native, python, auto or generic")
    if coupling == "gauss-seidel" and engine != "generic":
        from .loop import gauss_seidel

        t, columns = gauss_seidel(pkg, name, h, n, engine)
        wanted = {f"{c}.{v}" for c, v in (conn.start for conn in pkg.connections)}
        return Result(t, {k: v for k, v in sorted(columns.items()) if k in wanted}, name or "", coupling, h)
    tmp = Path(tempfile.mkdtemp(prefix="flexjoint-ssp-"))
    slaves: dict[str, FMU2Slave] = {}
    try:
        with zipfile.ZipFile(pkg.path) as z:
            z.extractall(tmp)
        for cname, comp in pkg.components.items():
            unzipped = extract(str(tmp / comp.source), str(tmp / "fmus" / cname))
            s = FMU2Slave(guid=comp.fmu.guid, unzipDirectory=unzipped, modelIdentifier=comp.fmu.identifier,
                          instanceName=cname)  # fmt: skip
            s.instantiate()
            s.setupExperiment(startTime=t0)
            mine = {k.split(".", 1)[1]: v for k, v in values.items() if k.split(".", 1)[0] == cname}
            if mine:
                vrs = [comp.fmu.variables[k].value_reference for k in mine]
                s.setReal(vrs, list(mine.values()))
            s.enterInitializationMode()
            s.exitInitializationMode()
            slaves[cname] = s
        vr = {(c, v): pkg.components[c].fmu.variables[v].value_reference
              for conn in pkg.connections for (c, v) in (conn.start, conn.end)}  # fmt: skip
        outputs = sorted({conn.start for conn in pkg.connections})
        order = _order(pkg)
        value: dict[tuple[str, str], float] = {}

        def read(component: str) -> None:
            mine = [o for o in outputs if o[0] == component]
            if mine:
                got = slaves[component].getReal([vr[o] for o in mine])
                value.update(zip(mine, got, strict=True))

        def feed(component: str) -> None:
            mine = [c for c in pkg.connections if c.end[0] == component]
            if mine:
                slaves[component].setReal([vr[c.end] for c in mine], [value[c.start] for c in mine])

        def gauss_seidel() -> None:
            for c in slaves:
                if c not in order:
                    read(c)
            for c in order:
                feed(c)
                read(c)
            for c in slaves:
                if c not in order:
                    feed(c)

        rows = np.empty((n + 1, len(outputs)))
        if coupling == "jacobi-zero":
            value.update({o: 0.0 for o in outputs})
            for c in slaves:
                feed(c)
            for c in slaves:
                read(c)
        else:
            gauss_seidel()
        for k in range(n + 1):
            rows[k] = [value[o] for o in outputs]
            if k == n:
                break
            t = t0 + k * h
            for s in slaves.values():
                s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            if coupling == "gauss-seidel":
                gauss_seidel()
            else:
                for c in slaves:
                    read(c)
                for c in slaves:
                    feed(c)
        columns = {f"{c}.{v}": rows[:, i] for i, (c, v) in enumerate(outputs)}
        return Result(t0 + h * np.arange(n + 1), columns, name or "", coupling, h)
    finally:
        for s in slaves.values():
            try:
                s.terminate()
                s.freeInstance()
            except Exception:  # noqa: BLE001 - a failed run still frees what it can
                pass
        shutil.rmtree(tmp, ignore_errors=True)
