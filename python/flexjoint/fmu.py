"""A thin, fast layer over fmpy's FMU2Slave and FMU3Slave: variables by name, errors with the FMU's log.

fmpy reads the model description, extracts and loads the binary (and instantiates an FMI 2
FMU); after that ``Slave`` calls the FMU's C functions itself (``raw``), with preallocated arrays
(``Slave.port``), which keeps a communication step at a few microseconds. ``check`` turns a
status above Warning into an FmuError carrying the FMU's log; the co-simulation engines use both.

``Slave`` is the FMI 2.0 edition (dist/<Id>.fmu), ``Slave3`` the FMI 3.0 one (dist/fmi3/<Id>.fmu)
with the same members; ``open_slave`` picks the class from the archive's fmiVersion.
"""

from __future__ import annotations

import ctypes
import itertools
import os
import shutil
import weakref
from ctypes import CFUNCTYPE, byref, c_bool, c_char_p, c_double, c_int, c_int64, c_size_t, c_void_p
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
from fmpy.fmi3 import FMU3Slave, fmi3FMUState, fmi3LogMessageCallback

try:  # fmpy's native proxy formats the printf-style message before it reaches Python
    from fmpy.logging import addLoggerProxy
except Exception:  # pragma: no cover - platform without the proxy library
    addLoggerProxy = None

from fmpy import calloc, free

STATUS = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]
# What Slave3's loop step answers when fmi3DoStep returned OK or Warning but asks to end the
# simulation (terminateSimulation) or stopped short of t + h (earlyReturn): a fixed-step loop
# cannot go on from there, so it counts as a failure (above Warning) and the log says why.
STEP_ENDED = 0x100


def status_text(status: int) -> str:
    if status == STEP_ENDED:
        return "early (terminateSimulation or earlyReturn)"
    return STATUS[status] if 0 <= status < len(STATUS) else str(status)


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
# The FMI 3 functions Slave3 calls. The typed getters and setters have an nValues argument after
# the values (equal to nvr here: the variables are scalars); fmi3Boolean is C's bool.
_ADDRESSES3 = CFUNCTYPE(c_int, c_void_p, c_void_p, c_size_t, c_void_p, c_size_t)  # vr[], nvr, value[], nValues
PROTOTYPES3 = {
    "fmi3InstantiateCoSimulation": CFUNCTYPE(
        c_void_p,  # fmi3Instance
        c_char_p,  # instanceName
        c_char_p,  # instantiationToken
        c_char_p,  # resourcePath
        c_bool,  # visible
        c_bool,  # loggingOn
        c_bool,  # eventModeUsed
        c_bool,  # earlyReturnAllowed
        c_void_p,  # requiredIntermediateVariables[]
        c_size_t,  # nRequiredIntermediateVariables
        c_void_p,  # instanceEnvironment
        fmi3LogMessageCallback,
        c_void_p,  # intermediateUpdate (none)
    ),
    "fmi3GetFloat64": _ADDRESSES3,
    "fmi3SetFloat64": _ADDRESSES3,
    "fmi3GetInt64": _ADDRESSES3,
    "fmi3SetInt64": _ADDRESSES3,
    "fmi3GetBoolean": _ADDRESSES3,
    "fmi3SetBoolean": _ADDRESSES3,
    # instance, t, h, noSetFMUStatePriorToCurrentPoint, then the addresses of eventHandlingNeeded,
    # terminateSimulation, earlyReturn (fmi3Boolean) and lastSuccessfulTime (fmi3Float64)
    "fmi3DoStep": CFUNCTYPE(c_int, c_void_p, c_double, c_double, c_bool, c_void_p, c_void_p, c_void_p, c_void_p),
    # instance, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime
    "fmi3EnterInitializationMode": CFUNCTYPE(c_int, c_void_p, c_bool, c_double, c_double, c_bool, c_double),
    "fmi3ExitInitializationMode": _COMPONENT,
    "fmi3Reset": _COMPONENT,
    "fmi3GetFMUState": _STATE,
    "fmi3SetFMUState": _STATE,
    "fmi3FreeFMUState": _STATE,
    "fmi3FreeInstance": CFUNCTYPE(None, c_void_p),
}


@dataclass
class LogRecord:
    status: int
    category: str
    message: str

    def __str__(self) -> str:
        return f"[{STATUS[self.status] if self.status < len(STATUS) else self.status}] {self.message}"


class FmuError(RuntimeError):
    """An FMI call answered Error or worse (or Slave3's STEP_ENDED); carries the FMU's log messages."""

    def __init__(self, instance: str, function: str, status: int, log: list[LogRecord]):
        self.instance, self.function, self.status, self.log = instance, function, status, list(log)
        text = "; ".join(r.message for r in log if r.status >= 2) or "no message logged"
        super().__init__(f"{instance}: {function} returned {status_text(status)}: {text}")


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
# FMI 3's logMessage has no instance name and no printf arguments: the message arrives formatted.
_ROUTER3 = fmi3LogMessageCallback(lambda env, status, category, message: _route(env, None, status, category, message))


class Slave:
    """One instance of an FMI 2.0 Co-Simulation FMU, created once and reused.

    What the co-simulation engines (cosim.py, native.py) need of it: ``component``, ``raw`` for
    the FMU's C functions, ``loop_functions`` (the get, set and step of a communication point, named
    ``LOOP_FUNCTIONS``), ``check``, ``vr``/``port``, ``name`` and ``description``. ``Slave3`` offers
    the same members for an FMI 3.0 archive.
    """

    fmi = 2  # the FMI edition this class loads
    LOOP_FUNCTIONS = ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep")
    FLOAT = "Real"  # fmpy's type name of the variables read and written through ``port``
    PROTOTYPES = PROTOTYPES

    def __init__(self, path: str | Path, instance_name: str | None = None, logging_on: bool = False):
        self.path = Path(path)
        self.description = read_model_description(str(self.path))
        edition = fmi_edition(self.description)
        if edition != self.fmi:
            raise ValueError(
                f"{self.path} is an FMI {self.description.fmiVersion} archive and {type(self).__name__} loads "
                f"FMI {self.fmi}.0: use {SLAVE_CLASSES[edition].__name__} (or open_slave, which reads the edition)"
                if edition in SLAVE_CLASSES
                else f"{self.path}: FMI {self.description.fmiVersion} is not supported"
            )
        if self.description.coSimulation is None:
            raise ValueError(f"{self.path} has no Co-Simulation interface")
        self.variables = {v.name: v for v in self.description.modelVariables}
        self.name = instance_name or self.description.modelName
        self.component = None
        self._unzipdir = extract(str(self.path))
        self.log: list[LogRecord] = []
        # fmpy's native logger proxy keeps ONE Python logger per process (a static in its C
        # library), so a logger per instance would route every FMU's messages to the instance
        # created last. One process-wide logger dispatches on the componentEnvironment (FMI 3:
        # instanceEnvironment) instead, which the FMU passes back untouched.
        self._env_id = _register(self)
        self._raw: dict[str, ctypes._CFuncPtr] = {}
        self._loop: tuple | None = None
        self._instantiate(logging_on)
        self.time = 0.0

    def _instantiate(self, logging_on: bool) -> None:
        self._callbacks = fmi2CallbackFunctions()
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
        self.fmu.instantiate(callbacks=self._callbacks, loggingOn=logging_on)
        self.component = self.fmu.component

    # ---- plumbing ---------------------------------------------------------------------------

    def _on_log(self, status, category, message):
        self.log.append(LogRecord(status, (category or b"").decode(), (message or b"").decode(errors="replace")))

    def raw(self, name: str):
        """The FMU's C function `name` (one of PROTOTYPES), with pointers passed as addresses."""
        f = self._raw.get(name)
        if f is None:
            try:
                prototype = self.PROTOTYPES[name]
            except KeyError:
                raise KeyError(f"{type(self).__name__} has no prototype for {name!r}") from None
            f = self._raw[name] = prototype(ctypes.cast(getattr(self.fmu.dll, name), c_void_p).value)
        return f

    def loop_functions(self) -> tuple:
        """The three calls of a communication point (``LOOP_FUNCTIONS``), taking their arguments as
        fmi2GetReal, fmi2SetReal and fmi2DoStep do: get(component, vr[], n, value[]), set(...),
        step(component, t, h, noSetFMUStatePriorToCurrentPoint)."""
        if self._loop is None:
            self._loop = self._make_loop_functions()
        return self._loop

    def _make_loop_functions(self) -> tuple:
        return tuple(self.raw(name) for name in self.LOOP_FUNCTIONS)

    def check(self, function: str, status: int) -> int:
        """The status of a call of `function`; above Warning an FmuError with the last log records."""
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
        get = self.LOOP_FUNCTIONS[0]
        self.check(get, self.loop_functions()[0](self.component, port.vrs, len(port), port.values))
        return port.values

    def write(self, port: Port, values) -> None:
        port.values[:] = values
        set_ = self.LOOP_FUNCTIONS[1]
        self.check(set_, self.loop_functions()[1](self.component, port.vrs, len(port), port.values))

    def do_step(self, t: float, h: float) -> None:
        self.check(self.LOOP_FUNCTIONS[2], self.loop_functions()[2](self.component, t, h, 1))
        self.time = t + h

    # ---- by name ----------------------------------------------------------------------------

    def set(self, **values) -> None:
        """Sets variables by name; enumerations accept item names or integers."""
        reals = {k: float(v) for k, v in values.items() if self._type(k) == self.FLOAT}
        others = {k: v for k, v in values.items() if k not in reals}
        if reals:
            self.write(self.port(*reals), list(reals.values()))
        if others:
            self._set_discrete(others)

    def _type(self, name: str) -> str:
        try:
            return self.variables[name].type
        except KeyError:
            raise KeyError(f"{self.description.modelName} has no variable {name!r}") from None

    def _set_discrete(self, values: dict) -> None:
        ints = {k: self._enum_value(k, v) for k, v in values.items()}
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
            self.raw(f"fmi{self.fmi}FreeInstance")(self.component)
            self.component = None
            self._raw.clear()  # the library is unloaded next: its addresses go stale
            self._loop = None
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


class Slave3(Slave):
    """One instance of an FMI 3.0 Co-Simulation FMU (fmpy's FMU3Slave loads it), the members of Slave.

    Float64 variables go through ``port`` (fmi3GetFloat64/fmi3SetFloat64), enumerations and Int64
    through fmi3SetInt64, Booleans through fmi3SetBoolean. ``loop_functions`` adapts
    fmi3GetFloat64/fmi3SetFloat64/fmi3DoStep to the fmi2 argument lists the Python engine calls;
    the step answers STEP_ENDED if the FMU asks to terminate or returns early (a fixed-step loop
    cannot continue). Instantiated without Event Mode and without early return.
    """

    fmi = 3
    LOOP_FUNCTIONS = ("fmi3GetFloat64", "fmi3SetFloat64", "fmi3DoStep")
    FLOAT = "Float64"
    PROTOTYPES = PROTOTYPES3

    def _instantiate(self, logging_on: bool) -> None:
        self.fmu = FMU3Slave(
            guid=self.description.guid,
            unzipDirectory=self._unzipdir,
            modelIdentifier=self.description.coSimulation.modelIdentifier,
            instanceName=self.name,
        )
        # fmpy's FMU3Slave.instantiate passes no instanceEnvironment, which the log router needs.
        resources = str(Path(self._unzipdir) / "resources") + os.sep
        self._no_variables = (ctypes.c_uint32 * 0)()
        component = self.raw("fmi3InstantiateCoSimulation")(
            self.name.encode(),
            self.description.guid.encode(),
            resources.encode(),
            False,  # visible
            logging_on,
            False,  # eventModeUsed
            False,  # earlyReturnAllowed
            ctypes.addressof(self._no_variables),
            0,
            self._env_id,
            _ROUTER3,
            None,
        )
        if not component:  # the FMU's log says why (a wrong instantiationToken, ...)
            error = FmuError(self.name, "fmi3InstantiateCoSimulation", 3, self.log[-20:])
            self._raw.clear()
            self.fmu.freeLibrary()
            shutil.rmtree(self._unzipdir, ignore_errors=True)
            _SLAVES.pop(self._env_id, None)
            raise error
        self.component = self.fmu.component = component
        # doStep's outputs: eventHandlingNeeded, terminateSimulation, earlyReturn; lastSuccessfulTime
        self._flags = (c_bool * 3)()
        self._last = c_double()

    def _make_loop_functions(self) -> tuple:
        get, set_, step = (self.raw(name) for name in self.LOOP_FUNCTIONS)
        flags = self._flags
        event, terminate, early = (ctypes.addressof(flags) + i * ctypes.sizeof(c_bool) for i in range(3))
        last_time = ctypes.addressof(self._last)
        owner = weakref.ref(self)  # not self: the closures are kept on self

        def get64(instance, vrs, n, values):
            return get(instance, vrs, n, values, n)

        def set64(instance, vrs, n, values):
            return set_(instance, vrs, n, values, n)

        def do_step(instance, t, h, no_set_prior):
            status = step(instance, t, h, no_set_prior, event, terminate, early, last_time)
            if status <= 1 and (flags[1] or flags[2]):
                return owner()._step_ended(t, h)
            return status

        return get64, set64, do_step

    def _step_ended(self, t: float, h: float) -> int:
        flags = self._flags
        said = ", ".join(name for name, on in (("terminateSimulation", flags[1]), ("earlyReturn", flags[2])) if on)
        self.log.append(
            LogRecord(
                3,
                "master",
                f"fmi3DoStep(t = {t!r}, h = {h!r}) set {said} (lastSuccessfulTime = {self._last.value!r}): "
                "the fixed-step loop stops here",
            )
        )
        return STEP_ENDED

    def _set_discrete(self, values: dict) -> None:
        groups: dict[str, dict] = {}
        for name, value in values.items():
            kind = self._type(name)
            if kind in ("Enumeration", "Int64"):
                groups.setdefault("fmi3SetInt64", {})[name] = self._enum_value(name, value)
            elif kind == "Boolean":
                groups.setdefault("fmi3SetBoolean", {})[name] = bool(value)
            else:
                raise TypeError(f"{self.name}: {name} is a {kind} variable, which Slave3 does not set")
        for function, chosen in groups.items():
            ctype = c_int64 if function == "fmi3SetInt64" else c_bool
            n = len(chosen)
            vrs = (fmi2ValueReference * n)(*(self.vr(k) for k in chosen))
            vals = (ctype * n)(*chosen.values())
            self.check(function, self.raw(function)(self.component, vrs, n, vals, n))

    def initialize(self, start_time: float = 0.0, tolerance: float | None = None, **parameters) -> None:
        """enterInitializationMode (tolerance and start time), parameters, exitInitializationMode (Step Mode)."""
        f = self.raw
        self.check(
            "fmi3EnterInitializationMode",
            f("fmi3EnterInitializationMode")(
                self.component, tolerance is not None, tolerance or 0.0, start_time, False, 0.0
            ),
        )
        if parameters:
            self.set(**parameters)
        self.check("fmi3ExitInitializationMode", f("fmi3ExitInitializationMode")(self.component))
        self.time = start_time

    def reset(self) -> None:
        self.check("fmi3Reset", self.raw("fmi3Reset")(self.component))
        self.log.clear()

    def get_state(self) -> fmi3FMUState:
        state = fmi3FMUState()
        self.check("fmi3GetFMUState", self.raw("fmi3GetFMUState")(self.component, byref(state)))
        return state

    def set_state(self, state: fmi3FMUState, time: float) -> None:
        self.check("fmi3SetFMUState", self.raw("fmi3SetFMUState")(self.component, state))
        self.time = time

    def free_state(self, state: fmi3FMUState) -> None:
        self.check("fmi3FreeFMUState", self.raw("fmi3FreeFMUState")(self.component, byref(state)))


SLAVE_CLASSES: dict[int, type[Slave]] = {2: Slave, 3: Slave3}  # by FMI edition


def fmi_edition(description) -> int:
    """2 or 3 (or another major version) from a model description's fmiVersion."""
    return int(str(description.fmiVersion).split(".")[0])


def default_fmi() -> int:
    """The FMI edition of the archives the masters load by default: ``$FLEXJOINT_FMI`` (2 or 3), else 2."""
    text = os.environ.get("FLEXJOINT_FMI", "") or "2"
    if text not in ("2", "3"):
        raise ValueError(f"FLEXJOINT_FMI must be 2 or 3, not {text!r}")
    return int(text)


def archive_fmi(path: str | Path) -> int:
    """The FMI edition of an .fmu archive (its modelDescription.xml)."""
    return fmi_edition(read_model_description(str(path)))


def open_slave(path: str | Path, instance_name: str | None = None, fmi: int | None = None, **options) -> Slave:
    """A Slave or a Slave3, as the archive's fmiVersion says; ``fmi`` (2 or 3), if given, must match it."""
    edition = archive_fmi(path)
    if fmi is not None and edition != fmi:
        raise ValueError(f"{path} is an FMI {edition} archive, not FMI {fmi}")
    if edition not in SLAVE_CLASSES:
        raise ValueError(f"{path}: FMI {edition} is not supported (FMI 2 or 3)")
    return SLAVE_CLASSES[edition](path, instance_name, **options)
