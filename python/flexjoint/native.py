"""The native co-simulation loop: dist/libcosim_loop.so (crate cosim-loop) through ctypes.

fmpy keeps doing what it is for (reading the model description, loading the binary,
instantiating, initializing, FMU states); the library only runs the fixed-step Gauss-Seidel loop
over the components and C functions of the Slaves (``Slave.component``, ``Slave.raw``): fmi2GetReal,
fmi2SetReal and fmi2DoStep of a Slave, fmi3GetFloat64, fmi3SetFloat64 and fmi3DoStep of a Slave3.
Its C ABI is documented in crates/cosim-loop/include/cosim_loop.h; a wiring is a list of ops, each a
get into or a set from a slice of the current row of a numpy buffer.

The library is built by scripts/build-fmus.sh (and so by scripts/run.sh) into dist/. Which loop
the masters use is their ``engine`` argument, by default ``$FLEXJOINT_ENGINE`` or ``"native"``:

- ``"native"``: this library; if it is missing, NativeLibraryMissing says so and how to build it;
- ``"python"``: the Python loop of cosim.GaussSeidel (the reference the tests compare against);
- ``"auto"``: native if the library is there, else the Python loop with a warning.

Both FMI editions of the FMUs run on either engine, bit for bit alike.
"""

from __future__ import annotations

import ctypes
import functools
import os
import warnings
from collections.abc import Callable, Sequence
from ctypes import (
    CFUNCTYPE,
    POINTER,
    Structure,
    c_char,
    c_char_p,
    c_double,
    c_int,
    c_int32,
    c_size_t,
    c_uint32,
    c_void_p,
)
from pathlib import Path

import numpy as np

from .fmu import STEP_ENDED, Slave
from .paths import DIST

LIBRARY_NAME = "libcosim_loop.so"
# Next to the package first (an installed copy), then the build output of scripts/build-fmus.sh.
SEARCH_PATH = (Path(__file__).resolve().parent / LIBRARY_NAME, DIST / LIBRARY_NAME)
ABI_VERSION = 2
ENGINES = ("native", "python", "auto")

OP_GET, OP_SET = 0, 1
FN_GET_REAL, FN_SET_REAL, FN_DO_STEP = 0, 1, 2  # CosimResult.function: index into Slave.LOOP_FUNCTIONS
COMPLETED, FMU_ERROR, STOPPED, REFUSED, INTERNAL = 0, 1, 2, -1, -2
# COSIM_STATUS_STEP_ENDED: an fmi3DoStep that set terminateSimulation or earlyReturn; the
# Python engine's code for the same (fmu.STEP_ENDED) is the same number.
STATUS_STEP_ENDED = STEP_ENDED

_CHECK = CFUNCTYPE(c_int, c_void_p, c_size_t, c_size_t)
_NO_CHECK = _CHECK()  # NULL


class NativeLibraryMissing(OSError):
    """The native loop was asked for, and dist/libcosim_loop.so is not there (or does not load)."""


class WiringRefused(ValueError):
    """The library refused a wiring or a buffer before calling any FMU function."""


class CosimFmu(Structure):
    _fields_ = [
        ("name", c_char_p),
        ("component", c_void_p),
        ("get_real", c_void_p),
        ("set_real", c_void_p),
        ("do_step", c_void_p),
        ("readable", POINTER(c_uint32)),
        ("n_readable", c_size_t),
        ("writable", POINTER(c_uint32)),
        ("n_writable", c_size_t),
        ("fmi_version", c_uint32),
    ]


class CosimOp(Structure):
    _fields_ = [
        ("kind", c_uint32),
        ("fmu", c_uint32),
        ("vrs", POINTER(c_uint32)),
        ("n", c_size_t),
        ("column", c_size_t),
    ]


class CosimWiring(Structure):
    _fields_ = [
        ("fmus", POINTER(CosimFmu)),
        ("n_fmus", c_size_t),
        ("ops", POINTER(CosimOp)),
        ("n_ops", c_size_t),
        ("row_ops", c_size_t),
        ("row_len", c_size_t),
    ]


class CosimRun(Structure):
    _fields_ = [
        ("rows", c_void_p),
        ("n_rows", c_size_t),
        ("row_len", c_size_t),
        ("times", c_void_p),
        ("n_times", c_size_t),
        ("steps", c_void_p),
        ("n_steps", c_size_t),
        ("check", _CHECK),
        ("check_user", c_void_p),
        ("check_every", c_size_t),
    ]


class CosimResult(Structure):
    _fields_ = [
        ("outcome", c_int32),
        ("fmu", c_uint32),
        ("function", c_uint32),
        ("status", c_int32),
        ("point", c_size_t),
        ("time", c_double),
        ("message", c_char * 256),
    ]

    @property
    def text(self) -> str:
        return self.message.decode("utf-8", errors="replace")


_CHOSEN: list[Path] = []  # use_library's path, searched first


def find_library() -> Path | None:
    return next((p for p in (*_CHOSEN, *SEARCH_PATH) if p.is_file()), None)


def use_library(path: str | Path) -> None:
    """Load the library from ``path`` from now on (a Dask worker's copy of the client's build,
    robust/evaluation.py); a loop made earlier keeps the library it has."""
    _CHOSEN[:] = [Path(path)]
    library.cache_clear()


@functools.cache
def library() -> ctypes.CDLL:
    """The loaded library, its ABI version and struct layouts checked (NativeLibraryMissing if absent)."""
    path = find_library()
    if path is None:
        raise NativeLibraryMissing(
            f"the native co-simulation loop {LIBRARY_NAME} is not built (looked in "
            f"{', '.join(str(p.parent) for p in SEARCH_PATH)}): run scripts/build-fmus.sh, "
            "or choose the Python loop with engine='python' (FLEXJOINT_ENGINE=python)"
        )
    try:
        lib = ctypes.CDLL(str(path))
    except OSError as error:
        raise NativeLibraryMissing(f"{path} does not load ({error}); rebuild it with scripts/build-fmus.sh") from None
    lib.cosim_abi_version.restype = c_uint32
    lib.cosim_struct_size.restype = c_size_t
    lib.cosim_struct_size.argtypes = (c_uint32,)
    lib.cosim_run.restype = c_int32
    lib.cosim_run.argtypes = (POINTER(CosimWiring), POINTER(CosimRun), POINTER(CosimResult))
    version = lib.cosim_abi_version()
    if version != ABI_VERSION:
        raise NativeLibraryMissing(
            f"{path} has ABI version {version}, this package needs {ABI_VERSION}: rebuild it with scripts/build-fmus.sh"
        )
    for i, struct in enumerate((CosimFmu, CosimOp, CosimWiring, CosimRun, CosimResult)):
        if lib.cosim_struct_size(i) != ctypes.sizeof(struct):
            raise NativeLibraryMissing(
                f"{path}: {struct.__name__} is {lib.cosim_struct_size(i)} bytes there, "
                f"{ctypes.sizeof(struct)} here: rebuild it with scripts/build-fmus.sh"
            )
    return lib


def default_engine() -> str:
    """``$FLEXJOINT_ENGINE``, else native."""
    return os.environ.get("FLEXJOINT_ENGINE", "") or "native"


def resolve_engine(engine: str | None, fmi: int = 2) -> str:
    """'native' or 'python' for the engine asked for (None: the default) and FMUs of FMI edition ``fmi``."""
    if fmi not in (2, 3):
        raise ValueError(f"fmi must be 2 or 3, not {fmi!r}")
    engine = engine or default_engine()
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {ENGINES}, not {engine!r}")
    if engine == "python":
        return engine
    try:
        library()
    except NativeLibraryMissing as error:
        if engine == "native":
            raise
        warnings.warn(f"{error}; using the Python loop", RuntimeWarning, stacklevel=3)
        return "python"
    return "native"


def _function(slave: Slave, name: str) -> int:
    """The address of the FMU's C function (the library calls it directly)."""
    return ctypes.cast(slave.raw(name), c_void_p).value


def _vr_array(vrs: Sequence[int]):
    return (c_uint32 * len(vrs))(*vrs)


def _settable(variable) -> bool:
    return variable.causality == "input" or (variable.causality == "parameter" and variable.variability == "tunable")


class NativeLoop:
    """A wiring of Slaves for the native loop, made once and run many times.

    ``ops``: (``"get"`` or ``"set"``, index into ``slaves``, variable names, first column), in the
    order of a communication point; the first ``row_ops`` fill a row (they are also made at the
    last point). The FMUs step in the order of ``slaves``.
    """

    def __init__(
        self, slaves: Sequence[Slave], ops: Sequence[tuple[str, int, Sequence[str], int]], row_ops: int, row_len: int
    ):
        self.lib = library()
        self.slaves = tuple(slaves)
        self._keep = []  # the ctypes arrays the structs point into
        self._fmus = (CosimFmu * len(self.slaves))()
        for i, slave in enumerate(self.slaves):
            reals = [v for v in slave.description.modelVariables if v.type == slave.FLOAT]
            readable = _vr_array([v.valueReference for v in reals])
            writable = _vr_array([v.valueReference for v in reals if _settable(v)])
            name = slave.name.encode()
            self._keep += [readable, writable, name]
            f = self._fmus[i]
            f.name, f.readable, f.n_readable, f.writable, f.n_writable = (
                name,
                readable,
                len(readable),
                writable,
                len(writable),
            )
            f.get_real, f.set_real, f.do_step = (_function(slave, n) for n in slave.LOOP_FUNCTIONS)
            f.fmi_version = slave.fmi
        self._ops = (CosimOp * len(ops))()
        for op, (kind, fmu, names, column) in zip(self._ops, ops, strict=True):
            if kind not in ("get", "set"):
                raise ValueError(f"op kind must be 'get' or 'set', not {kind!r}")
            vrs = _vr_array([self.slaves[fmu].vr(n) for n in names])
            self._keep.append(vrs)
            op.kind, op.fmu, op.vrs, op.n, op.column = OP_GET if kind == "get" else OP_SET, fmu, vrs, len(vrs), column
        self._wiring = CosimWiring(self._fmus, len(self.slaves), self._ops, len(ops), row_ops, row_len)
        self._run = CosimRun()
        self._result = CosimResult()
        self._check: Callable[[int, int], bool] | None = None
        self._check_error: BaseException | None = None
        self._c_check = _CHECK(self._on_check)  # lives as long as the loop

    def _on_check(self, _user, first: int, last: int) -> int:
        try:
            return 1 if self._check(first, last) else 0
        except BaseException as error:  # noqa: BLE001 - re-raised by run(); nothing may unwind into C
            self._check_error = error
            return 1

    def run(
        self,
        rows: np.ndarray,
        times: np.ndarray,
        steps: np.ndarray,
        check: Callable[[int, int], bool] | None = None,
        check_every: int = 0,
    ) -> CosimResult:
        """Runs the loop over ``rows`` (float64, C-contiguous, one row per point); ``check(first,
        last)`` returning true stops it. Returns the library's result (outcome, and where it stopped);
        a refused wiring or buffer raises WiringRefused."""
        for name, a in (("rows", rows), ("times", times), ("steps", steps)):
            if not (isinstance(a, np.ndarray) and a.dtype == np.float64 and a.flags.c_contiguous):
                raise WiringRefused(f"{name} must be a C-contiguous float64 numpy array")
        if rows.ndim != 2 or times.ndim != 1 or steps.ndim != 1:
            raise WiringRefused(
                f"rows must be 2-D, times and steps 1-D (got {rows.shape}, {times.shape}, {steps.shape})"
            )
        for f, slave in zip(self._fmus, self.slaves, strict=True):
            if slave.component is None:
                raise WiringRefused(f"{slave.name} is closed")
            f.component = slave.component
        r = self._run
        r.rows, r.n_rows, r.row_len = rows.ctypes.data, rows.shape[0], rows.shape[1]
        r.times, r.n_times = times.ctypes.data, times.shape[0]
        r.steps, r.n_steps = steps.ctypes.data, steps.shape[0]
        if check is None:
            r.check, r.check_every = _NO_CHECK, 0
        else:
            r.check, r.check_every = self._c_check, int(check_every)
        self._check, self._check_error = check, None
        result = self._result
        try:
            self.lib.cosim_run(self._wiring, r, result)
        finally:
            self._check = None
        if self._check_error is not None:
            error, self._check_error = self._check_error, None
            raise error
        if result.outcome == REFUSED:
            raise WiringRefused(result.text)
        if result.outcome == INTERNAL:
            raise RuntimeError(result.text)
        return result

    def raise_fmu_error(self, result: CosimResult) -> None:
        """Raises the FmuError the failing FMU's Slave raises for this status (with its log)."""
        slave = self.slaves[result.fmu]
        slave.check(slave.LOOP_FUNCTIONS[result.function], result.status)
        raise AssertionError(f"status {result.status} raised no FmuError")  # pragma: no cover
