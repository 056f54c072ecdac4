"""The project's master (cosim.GaussSeidel) built from an SSP package: the SSD is the one place the
loop's wiring comes from (docs/ssp.md).

The SSD's components are sorted by what they do in the connections: a component without inputs
is a source (the reference FMUs), the one whose outputs depend directly on its inputs is the
controller, the remaining one the plant. Connections source → controller become the wiring's
``reference``, plant → controller ``measured``, controller → plant ``command``; the plant's other
outputs are ``logged``. The sources have no inputs and their outputs are functions of time, so
they are stepped over the time grid first and their outputs at t_k handed to the engine as its
reference signals at t_k: exactly what a Gauss-Seidel loop over all components gives.
"""

from __future__ import annotations

import shutil
import tempfile
import zipfile
from pathlib import Path

import numpy as np

from ..cosim import GaussSeidel, Wiring
from ..fmu import Slave
from .fmu_info import SspError
from .read import Package


def roles(pkg: Package) -> tuple[list[str], str, str]:
    """(sources, controller, plant) of a package's system; an SspError if it is not such a loop."""
    fed = {c.end[0] for c in pkg.connections}
    sources = [n for n in pkg.components if n not in fed]
    feedthrough = [n for n in pkg.components if n in fed and pkg.components[n].fmu.feedthrough]
    rest = [n for n in pkg.components if n in fed and n not in feedthrough]
    if len(feedthrough) != 1 or len(rest) != 1:
        raise SspError(
            f"{pkg.path}: the master runs one controller (outputs depending on its inputs) and one plant, "
            f"here {feedthrough or 'no controller'} and {rest or 'no plant'}"
        )
    return sources, feedthrough[0], rest[0]


def wiring(pkg: Package) -> tuple[Wiring, dict[str, tuple[str, str]]]:
    """The engine's wiring, and for each reference column the source output that feeds it."""
    sources, controller, plant = roles(pkg)
    reference, measured, command, feeds = [], [], [], {}
    for c in pkg.connections:
        (se, sv), (ee, ev) = c.start, c.end
        if se in sources and ee == controller:
            reference.append(ev)
            feeds[ev] = c.start
        elif se == plant and ee == controller:
            measured.append((sv, ev))
        elif se == controller and ee == plant:
            command.append((sv, ev))
        else:
            raise SspError(f"{pkg.path}: connection {se}.{sv} -> {ee}.{ev} is not part of a plant-controller loop")
    taken = {s for s, _ in measured}
    logged = [
        v.name for v in pkg.components[plant].fmu.variables.values() if v.causality == "output" and v.name not in taken
    ]
    return Wiring(tuple(reference), tuple(measured), tuple(command), tuple(logged)), feeds


def _values(values: dict[str, float], component: str) -> dict[str, float]:
    return {k.split(".", 1)[1]: v for k, v in values.items() if k.split(".", 1)[0] == component}


def gauss_seidel(pkg: Package, set_name: str | None, h: float, n: int, engine: str | None = None):
    """Runs the package's loop through GaussSeidel; (t, {"component.variable": samples})."""
    sources, controller, plant = roles(pkg)
    w, feeds = wiring(pkg)
    values = pkg.parameter_set(set_name)
    tmp = Path(tempfile.mkdtemp(prefix="flexjoint-ssp-"))
    try:
        with zipfile.ZipFile(pkg.path) as z:
            for c in pkg.components.values():
                z.extract(c.source, tmp)
        t = np.arange(n + 1) * h + pkg.start_time
        signals: dict[tuple[str, str], np.ndarray] = {}
        for name in sources:
            wanted = sorted({start[1] for start in feeds.values() if start[0] == name})
            source = Slave(tmp / pkg.components[name].source, name)
            try:
                source.initialize(start_time=pkg.start_time, **_values(values, name))
                port = source.port(*wanted)
                out = np.empty((n + 1, len(wanted)))
                for k in range(n + 1):
                    out[k] = source.read(port)
                    if k < n:
                        source.do_step(float(t[k]), h)
            finally:
                source.close()
            signals.update({(name, v): out[:, i] for i, v in enumerate(wanted)})
        reference = np.column_stack([signals[feeds[r]] for r in w.reference])
        p = Slave(tmp / pkg.components[plant].source, plant)
        c = Slave(tmp / pkg.components[controller].source, controller)
        with GaussSeidel(p, c, w, engine=engine) as loop:
            loop.configure(plant=_values(values, plant), controller=_values(values, controller))
            run = loop.run(reference, h)
        col = loop.layout.column
        columns = {f"{a}.{v}": s for (a, v), s in signals.items()}
        columns.update({f"{plant}.{s}": run.rows[:, col[s]] for s, _ in w.measured})
        columns.update({f"{plant}.{s}": run.rows[:, col[s]] for s in w.logged})
        columns.update({f"{controller}.{s}": run.rows[:, col[s]] for s, _ in w.command})
        return t, columns
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
