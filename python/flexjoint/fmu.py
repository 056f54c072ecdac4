"""A thin, fast layer over fmpy's FMU2Slave: variables by name, errors with the FMU's log.

fmpy reads the model description, extracts and loads the binary and instantiates it; after that
``Slave`` calls the FMU's C functions itself (``raw``), with preallocated arrays (``Slave.port``),
which keeps a communication step at a few microseconds. ``check`` turns a status above
fmi2Warning into an FmuError carrying the FMU's log; the co-simulation engines use both.
"""

from __future__ import annotations

import ctypes
import itertools
import shutil
import weakref
from ctypes import CFUNCTYPE, byref, c_double, c_int, c_size_t, c_void_p
from dataclasses import dataclass, field
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2FMUstate,
    fmi2Integer,
    fmi2Real,
    fmi2ValueReference,
)

try:  # fmpy's native proxy formats the printf-style message before it reaches Python
    from fmpy.logging import addLoggerProxy
except Exception:  # pragma: no cover - platform without the proxy library
    addLoggerProxy = None

from fmpy import calloc, free

STATUS = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]

# Prototypes of the FMI 2 functions Slave calls, taking plain addresses (c_void_p) where the
# standard has pointers: ctypes converts an int far faster than a typed array, and a ctypes array
# or byref() is accepted as well. fmi2Component is the first argument of each.
_ADDRESSES = CFUNCTYPE(c_int, c_void_p, c_void_p, c_size_t, c_void_p)  # vr[], nvr, value[]
_COMPONENT = CFUNCTYPE(c_int, c_void_p)
_STATE = CFUNCTYPE(c_int, c_void_p, c_void_p)  # fmi2FMUstate or a pointer to one
PROTOTYPES = {
    "fmi2GetReal": _ADDRESSES,
    "fmi2SetReal": _ADDRESSES,
    "fmi2GetInteger": _ADDRESSES,
    "fmi2SetInteger": _ADDRESSES,
    "fmi2DoStep": CFUNCTYPE(c_int, c_void_p, c_double, c_double, c_int),
    "fmi2SetupExperiment": CFUNCTYPE(c_int, c_void_p, c_int, c_double, c_double, c_int, c_double),
    "fmi2EnterInitializationMode": _COMPONENT,
    "fmi2ExitInitializationMode": _COMPONENT,
    "fmi2Reset": _COMPONENT,
    "fmi2GetFMUstate": _STATE,
    "fmi2SetFMUstate": _STATE,
    "fmi2FreeFMUstate": _STATE,
    "fmi2FreeInstance": CFUNCTYPE(None, c_void_p),
}


@dataclass
class LogRecord:
    status: int
    category: str
    message: str

    def __str__(self) -> str:
        return f"[{STATUS[self.status] if self.status < len(STATUS) else self.status}] {self.message}"


class FmuError(RuntimeError):
    """An FMI call answered fmi2Error or worse; carries the FMU's log messages."""

    def __init__(self, instance: str, function: str, status: int, log: list[LogRecord]):
        self.instance, self.function, self.status, self.log = instance, function, status, list(log)
        text = "; ".join(r.message for r in log if r.status >= 2) or "no message logged"
        super().__init__(
            f"{instance}: {function} returned {STATUS[status] if status < len(STATUS) else status}: {text}"
        )


@dataclass
class Port:
    """A fixed list of Real variables read or written with one FMI call."""

    names: tuple[str, ...]
    vrs: ctypes.Array
    values: ctypes.Array = field(repr=False)

    def __len__(self) -> int:
        return len(self.names)


_SLAVES: dict[int, weakref.ref[Slave]] = {}
_NEXT_ID = itertools.count(1)


def _register(slave: Slave) -> int:
    key = next(_NEXT_ID)
    _SLAVES[key] = weakref.ref(slave)
    return key


def _route(env, _name, status, category, message) -> None:
    ref = _SLAVES.get(env or 0)
    slave = ref() if ref is not None else None
    if slave is not None:
        slave._on_log(status, category, message)


_ROUTER = fmi2CallbackLoggerTYPE(_route)  # module-level: lives as long as any FMU can call it


class Slave:
    """One instance of a Co-Simulation FMU, created once and reused.

    What the co-simulation engines (cosim.py, native.py) need of it: ``component``, ``raw`` for
    fmi2GetReal, fmi2SetReal and fmi2DoStep, ``check``, ``vr``/``port``, ``name`` and
    ``description``. An FMI 3 edition (fmpy's FMU3Slave) would offer the same members, its
    ``raw`` adapting fmi3GetFloat64/fmi3SetFloat64/fmi3DoStep to those three signatures.
    """

    def __init__(self, path: str | Path, instance_name: str | None = None, logging_on: bool = False):
        self.path = Path(path)
        self.description = read_model_description(str(self.path))
        self.variables = {v.name: v for v in self.description.modelVariables}
        self.name = instance_name or self.description.modelName
        self._unzipdir = extract(str(self.path))
        self.log: list[LogRecord] = []
        self._callbacks = fmi2CallbackFunctions()
        # fmpy's native logger proxy keeps ONE Python logger per process (a static in its C
        # library), so a logger per instance would route every FMU's messages to the instance
        # created last. One process-wide logger dispatches on the componentEnvironment instead,
        # which the FMU passes back untouched.
        self._env_id = _register(self)
        self._callbacks.logger = _ROUTER
        self._callbacks.componentEnvironment = ctypes.c_void_p(self._env_id)
        self._callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self._callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        if addLoggerProxy is not None:
            addLoggerProxy(byref(self._callbacks))
        self.fmu = FMU2Slave(
            guid=self.description.guid,
            unzipDirectory=self._unzipdir,
            modelIdentifier=self.description.coSimulation.modelIdentifier,
            instanceName=self.name,
        )
        self._raw: dict[str, ctypes._CFuncPtr] = {}
        self.fmu.instantiate(callbacks=self._callbacks, loggingOn=logging_on)
        self.component = self.fmu.component
        self.time = 0.0

    # ---- plumbing ---------------------------------------------------------------------------

    def _on_log(self, status, category, message):
        self.log.append(LogRecord(status, (category or b"").decode(), (message or b"").decode(errors="replace")))

    def raw(self, name: str):
        """The FMU's C function `name` (one of PROTOTYPES), with pointers passed as addresses."""
        f = self._raw.get(name)
        if f is None:
            try:
                prototype = PROTOTYPES[name]
            except KeyError:
                raise KeyError(f"Slave has no prototype for {name!r}") from None
            f = self._raw[name] = prototype(ctypes.cast(getattr(self.fmu.dll, name), c_void_p).value)
        return f

    def check(self, function: str, status: int) -> int:
        """The status of a call of `function`; above fmi2Warning an FmuError with the last log records."""
        if status > 1:
            raise FmuError(self.name, function, status, self.log[-20:])
        return status

    def vr(self, name: str) -> int:
        try:
            return self.variables[name].valueReference
        except KeyError:
            raise KeyError(f"{self.description.modelName} has no variable {name!r}") from None

    def port(self, *names: str) -> Port:
        n = len(names)
        return Port(names, (fmi2ValueReference * n)(*(self.vr(x) for x in names)), (fmi2Real * n)())

    def read(self, port: Port) -> ctypes.Array:
        self.check("fmi2GetReal", self.raw("fmi2GetReal")(self.component, port.vrs, len(port), port.values))
        return port.values

    def write(self, port: Port, values) -> None:
        port.values[:] = values
        self.check("fmi2SetReal", self.raw("fmi2SetReal")(self.component, port.vrs, len(port), port.values))

    def do_step(self, t: float, h: float) -> None:
        self.check("fmi2DoStep", self.raw("fmi2DoStep")(self.component, t, h, 1))
        self.time = t + h

    # ---- by name ----------------------------------------------------------------------------

    def set(self, **values) -> None:
        """Sets variables by name; enumerations accept item names or integers."""
        reals = {k: float(v) for k, v in values.items() if self.variables[k].type == "Real"}
        ints = {k: self._enum_value(k, v) for k, v in values.items() if self.variables[k].type != "Real"}
        if reals:
            self.write(self.port(*reals), list(reals.values()))
        if ints:
            vrs = (fmi2ValueReference * len(ints))(*(self.vr(k) for k in ints))
            vals = (fmi2Integer * len(ints))(*ints.values())
            self.check("fmi2SetInteger", self.raw("fmi2SetInteger")(self.component, vrs, len(ints), vals))

    def _enum_value(self, name: str, value) -> int:
        if isinstance(value, str):
            items = self.variables[name].declaredType.items
            for item in items:
                if item.name == value:
                    return int(item.value)
            raise ValueError(f"{name}: {value!r} is not one of {[i.name for i in items]}")
        return int(value)

    def get(self, *names: str) -> dict[str, float]:
        return dict(zip(names, self.read(self.port(*names)), strict=True))

    # ---- life cycle -------------------------------------------------------------------------

    def initialize(self, start_time: float = 0.0, tolerance: float | None = None, **parameters) -> None:
        """setupExperiment, enterInitializationMode, parameters, exitInitializationMode."""
        f = self.raw
        self.check(
            "fmi2SetupExperiment",
            f("fmi2SetupExperiment")(self.component, tolerance is not None, tolerance or 0.0, start_time, 0, 0.0),
        )
        self.check("fmi2EnterInitializationMode", f("fmi2EnterInitializationMode")(self.component))
        if parameters:
            self.set(**parameters)
        self.check("fmi2ExitInitializationMode", f("fmi2ExitInitializationMode")(self.component))
        self.time = start_time

    def reset(self) -> None:
        self.check("fmi2Reset", self.raw("fmi2Reset")(self.component))
        self.log.clear()

    def get_state(self) -> fmi2FMUstate:
        state = fmi2FMUstate()
        self.check("fmi2GetFMUstate", self.raw("fmi2GetFMUstate")(self.component, byref(state)))
        return state

    def set_state(self, state: fmi2FMUstate, time: float) -> None:
        self.check("fmi2SetFMUstate", self.raw("fmi2SetFMUstate")(self.component, state))
        self.time = time

    def free_state(self, state: fmi2FMUstate) -> None:
        self.check("fmi2FreeFMUstate", self.raw("fmi2FreeFMUstate")(self.component, byref(state)))

    def close(self) -> None:
        if self.component is not None:
            self.raw("fmi2FreeInstance")(self.component)
            self.component = None
            self._raw.clear()  # the library is unloaded next: its addresses go stale
            self.fmu.freeLibrary()
            shutil.rmtree(self._unzipdir, ignore_errors=True)
            _SLAVES.pop(self._env_id, None)

    def __enter__(self) -> Slave:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self):  # pragma: no cover - best effort at interpreter exit
        try:
            self.close()
        except Exception:
            pass
