"""The uncertainty set of the robust study: plant parameter ranges, the experiment and the sample.

A set is a small TOML or JSON file (chosen by the extension; the default is
``python/flexjoint/data/uncertainty-default.toml``)::

    [parameters.m_link]       # one table per uncertain plant parameter (a plant FMU parameter)
    range = [0.0, 1.0]        #   lower and upper bound, or
    nominal = 0.0             #   the nominal value (default: the FMU's default, else the mid-range)
    [parameters.K]
    nominal = 10.658
    relative = 0.20           #   the range nominal·(1 ± relative)
    # distribution = "uniform" (default) or "normal" with std = ... (truncated to the range)

    [plant]                   # fixed plant parameters, the same for every plant (d_link, g, ...)
    d_link = 0.5

    [payload]                 # how the link inertia follows the payload
    inertia = "point-mass"    #   J_l = J_l0 + m_link·(d_link/2)²; "none": J_l as given
    J_l0 = 0.00173

    [experiment]              # kind "step" or "sine", amplitude, frequency (sine), horizon, h
    [sampling]                # method "lhs" or "random", seed, corners, samples, full_samples,
                              # tune_samples, full_tune_samples

Everything is checked when the file is read (``UncertaintyError``, a ValueError naming the file,
the key and the problem): unknown tables, keys or parameter names, ranges that are empty
(lower = upper: a fixed value belongs under [plant]), inverted or outside
what the FMU accepts (inertias and stiffness > 0, the rest ≥ the declared minimum), non-finite
numbers, a bad experiment or sampling section.

The plants of a study, in a fixed order: the nominal plant (index 0), the 2^d corners of the box
(itertools.product order over the parameters in file order, lower bound first), then the sample:
a scrambled Latin hypercube of ``samples`` points (scipy.stats.qmc, seeded) mapped through each
parameter's distribution. The robust tuner's fixed sample uses seed + 1, so the evaluation sample is
out of sample for the tuner (the corners are shared).
"""

from __future__ import annotations

import itertools
import json
import math
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..paper import PLANT

DEFAULT_FILE = Path(__file__).resolve().parents[1] / "data" / "uncertainty-default.toml"

# The plant FMU's parameters (MODEL.md §1) and the lower bounds it enforces: strictly positive for
# inertias and stiffness, non-negative for damping, mass and length.
PLANT_PARAMETERS = (
    "J_m",
    "J_l",
    "K",
    "C",
    "m_link",
    "d_link",
    "g",
    "theta_l_start",
    "omega_l_start",
    "theta_m_start",
    "omega_m_start",
)
POSITIVE = ("J_m", "J_l", "K")
NON_NEGATIVE = ("C", "m_link", "d_link")
PLANT_DEFAULTS = {**PLANT, "theta_l_start": 0.0, "omega_l_start": 0.0, "theta_m_start": 0.0, "omega_m_start": 0.0}

TOP_KEYS = ("parameters", "plant", "payload", "experiment", "sampling")
PARAMETER_KEYS = ("range", "relative", "nominal", "distribution", "std")
PAYLOAD_KEYS = ("inertia", "J_l0")
EXPERIMENT_KEYS = ("kind", "amplitude", "frequency", "horizon", "h", "velocity_feedback")
SAMPLING_KEYS = ("method", "seed", "corners", "samples", "full_samples", "tune_samples", "full_tune_samples")
MAX_CORNER_DIMENSIONS = 10


class UncertaintyError(ValueError):
    """A bad uncertainty-set file or value, with the file and the key it is about."""


@dataclass(frozen=True)
class Parameter:
    """One uncertain plant parameter: its bounds, nominal value and distribution over the bounds."""

    name: str
    low: float
    high: float
    nominal: float
    distribution: str = "uniform"  # or "normal": N(nominal, std²) truncated to [low, high]
    std: float | None = None

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        """Maps u ∈ [0, 1) (a Latin-hypercube column) to the parameter's distribution."""
        if self.distribution == "uniform":
            return self.low + u * (self.high - self.low)
        from scipy.stats import truncnorm

        a, b = (self.low - self.nominal) / self.std, (self.high - self.nominal) / self.std
        return np.clip(truncnorm.ppf(u, a, b, loc=self.nominal, scale=self.std), self.low, self.high)

    def describe(self) -> dict:
        optional = ("std",) if self.std is not None else ()
        return {k: getattr(self, k) for k in ("name", "low", "high", "nominal", "distribution", *optional)}


@dataclass(frozen=True)
class ExperimentSpec:
    kind: str = "step"
    amplitude: float = 1.0
    frequency: float = 1.0
    horizon: float = 2.0
    h: float = 1e-3
    velocity_feedback: str = "Motor"  # P-PI inner loop

    @property
    def steps(self) -> int:
        return int(round(self.horizon / self.h))

    @property
    def theta_eq(self) -> float:
        """The reference the loop settles at (linearisation point): A for the step, 0 for the sine."""
        return self.amplitude if self.kind == "step" else 0.0

    def reference(self):
        from ..references import Sine, Step

        return Step(self.amplitude) if self.kind == "step" else Sine(self.amplitude, self.frequency)

    def describe(self) -> dict:
        optional = ("frequency",) if self.kind == "sine" else ()  # a step has no frequency
        return {k: getattr(self, k) for k in ("kind", "amplitude", "horizon", "h", "velocity_feedback", *optional)}


@dataclass(frozen=True)
class Sampling:
    method: str = "lhs"
    seed: int = 14
    corners: bool = True
    samples: int = 240
    full_samples: int = 4080
    tune_samples: int = 8
    full_tune_samples: int = 48


@dataclass(frozen=True)
class Plant:
    """One plant of the set: its index in the study, how it was drawn, its uncertain values."""

    index: int
    kind: str  # "nominal", "corner" or "sample"
    values: tuple  # ((name, value), ...) of the uncertain parameters, in the set's order
    parameters: tuple  # ((name, value), ...) every plant parameter set on the FMU

    @property
    def fmu_parameters(self) -> dict:
        return dict(self.parameters)

    def value(self, name: str) -> float:
        return dict(self.parameters)[name]


@dataclass(frozen=True)
class UncertaintySet:
    parameters: tuple[Parameter, ...]
    fixed: tuple = ()  # ((name, value), ...) from [plant]
    payload_inertia: str = "point-mass"
    J_l0: float = PLANT["J_l"]
    experiment: ExperimentSpec = field(default_factory=ExperimentSpec)
    sampling: Sampling = field(default_factory=Sampling)
    source: str = "<built-in>"

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.parameters)

    def parameter(self, name: str) -> Parameter:
        return next(p for p in self.parameters if p.name == name)

    # ---- plants --------------------------------------------------------------------------

    def plant_parameters(self, values: dict) -> dict:
        """Every FMU parameter of the plant with these uncertain values (J_l from the payload)."""
        p = {**PLANT, **dict(self.fixed), **values}
        if self.payload_inertia == "point-mass":
            p["J_l"] = self.J_l0 + p["m_link"] * (p["d_link"] / 2.0) ** 2
        return {k: float(v) for k, v in p.items()}

    def _plant(self, index: int, kind: str, values: dict) -> Plant:
        values = {n: float(values[n]) for n in self.names}
        return Plant(index, kind, tuple(values.items()), tuple(self.plant_parameters(values).items()))

    def nominal(self) -> Plant:
        return self._plant(0, "nominal", {p.name: p.nominal for p in self.parameters})

    def corners(self) -> list[Plant]:
        if not self.sampling.corners or not self.parameters:
            return []
        out = []
        for i, combo in enumerate(itertools.product(*((p.low, p.high) for p in self.parameters))):
            out.append(self._plant(1 + i, "corner", dict(zip(self.names, combo, strict=True))))
        return out

    def sample(self, n: int, seed: int, first_index: int) -> list[Plant]:
        """n plants drawn with this seed (Latin hypercube or iid uniform in the unit cube)."""
        if n <= 0 or not self.parameters:
            return []
        d = len(self.parameters)
        if self.sampling.method == "lhs":
            from scipy.stats import qmc

            u = qmc.LatinHypercube(d, rng=np.random.default_rng(seed)).random(n)
        else:
            u = np.random.default_rng(seed).random((n, d))
        cols = [p.from_unit(u[:, j]) for j, p in enumerate(self.parameters)]
        return [
            self._plant(
                first_index + i, "sample", {p.name: float(c[i]) for p, c in zip(self.parameters, cols, strict=True)}
            )
            for i in range(n)
        ]

    def evaluation_plants(self, samples: int | None = None) -> list[Plant]:
        """Nominal, corners, then the seeded sample (``samples`` or the file's reduced size)."""
        n = self.sampling.samples if samples is None else samples
        corners = self.corners()
        return [self.nominal(), *corners, *self.sample(n, self.sampling.seed, 1 + len(corners))]

    def tuning_plants(self, samples: int | None = None) -> list[Plant]:
        """The robust tuner's fixed set: the corners and a sample with seed + 1 (no nominal: it is
        inside the box; the tuner's result is evaluated at the nominal plant separately)."""
        n = self.sampling.tune_samples if samples is None else samples
        corners = self.corners()
        return [*corners, *self.sample(n, self.sampling.seed + 1, 1 + len(corners))]

    def describe(self) -> dict:
        return {
            "source": self.source,
            "parameters": [p.describe() for p in self.parameters],
            "fixed": dict(self.fixed),
            "payload_inertia": self.payload_inertia,
            "J_l_formula": (
                "J_l = J_l0 + m_link*(d_link/2)^2" if self.payload_inertia == "point-mass" else "J_l fixed"
            ),
            "J_l0": self.J_l0,
            "experiment": self.experiment.describe(),
            "sampling": self.sampling.__dict__.copy(),
        }

    def with_experiment(self, **changes) -> UncertaintySet:
        return replace(self, experiment=_experiment({**self.experiment.describe(), **changes}, self.source))


# ---- reading and checking -------------------------------------------------------------------


def _fail(source: str, where: str, problem: str):
    raise UncertaintyError(f"{source}: {where}: {problem}")


def _number(source: str, where: str, x, *, integer: bool = False) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        _fail(source, where, f"expected a number, got {x!r}")
    if not math.isfinite(x):
        _fail(source, where, f"must be finite, got {x!r}")
    if integer and int(x) != x:
        _fail(source, where, f"expected an integer, got {x!r}")
    return int(x) if integer else float(x)


def _table(source: str, where: str, x) -> dict:
    if not isinstance(x, dict):
        _fail(source, where, f"expected a table, got {x!r}")
    return x


def _keys(source: str, where: str, table: dict, allowed) -> None:
    unknown = [k for k in table if k not in allowed]
    if unknown:
        _fail(
            source,
            where,
            f"unknown key{'s' if len(unknown) > 1 else ''} {', '.join(map(repr, unknown))} "
            f"(allowed: {', '.join(allowed)})",
        )


def _check_bound(source: str, where: str, name: str, value: float) -> None:
    if name in POSITIVE and not value > 0.0:
        _fail(source, where, f"{name} must be > 0 for the plant FMU, got {value!r}")
    if name in NON_NEGATIVE and value < 0.0:
        _fail(source, where, f"{name} must be ≥ 0 for the plant FMU, got {value!r}")


def _plant_name(source: str, where: str, name: str) -> None:
    if name not in PLANT_PARAMETERS:
        _fail(source, where, f"unknown plant parameter {name!r} (the plant FMU has {', '.join(PLANT_PARAMETERS)})")


def _parameter(source: str, name: str, spec) -> Parameter:
    where = f"parameters.{name}"
    _plant_name(source, where, name)
    spec = _table(source, where, spec)
    _keys(source, where, spec, PARAMETER_KEYS)
    nominal = None if "nominal" not in spec else _number(source, f"{where}.nominal", spec["nominal"])
    if ("range" in spec) == ("relative" in spec):
        _fail(source, where, "give exactly one of range = [low, high] or relative = fraction (with nominal)")
    if "range" in spec:
        r = spec["range"]
        if not isinstance(r, (list, tuple)) or len(r) != 2:
            _fail(source, f"{where}.range", f"expected [low, high], got {r!r}")
        low, high = (_number(source, f"{where}.range", x) for x in r)
    else:
        rel = _number(source, f"{where}.relative", spec["relative"])
        if not 0.0 < rel < 1.0:
            _fail(source, f"{where}.relative", f"must be in (0, 1), got {rel!r}")
        base = PLANT_DEFAULTS[name] if nominal is None else nominal
        if base == 0.0:
            _fail(source, where, "relative needs a non-zero nominal value")
        low, high = sorted((base * (1.0 - rel), base * (1.0 + rel)))
    if low > high:
        _fail(source, f"{where}.range", f"inverted range [{low!r}, {high!r}] (low > high)")
    if low == high:
        _fail(source, f"{where}.range", f"empty range [{low!r}, {high!r}]: a fixed value belongs in [plant]")
    _check_bound(source, f"{where}.range", name, low)
    if nominal is None:
        default = PLANT_DEFAULTS[name]
        nominal = default if low <= default <= high else 0.5 * (low + high)
    if not low <= nominal <= high:
        _fail(source, f"{where}.nominal", f"{nominal!r} is outside the range [{low!r}, {high!r}]")
    distribution = spec.get("distribution", "uniform")
    if distribution not in ("uniform", "normal"):
        _fail(source, f"{where}.distribution", f"unknown distribution {distribution!r} (uniform or normal)")
    std = None
    if distribution == "normal":
        if "std" not in spec:
            _fail(source, where, "a normal distribution needs std")
        std = _number(source, f"{where}.std", spec["std"])
        if std <= 0.0:
            _fail(source, f"{where}.std", f"must be > 0, got {std!r}")
    elif "std" in spec:
        _fail(source, f"{where}.std", 'std applies to distribution = "normal" only')
    return Parameter(name, low, high, nominal, distribution, std)


def _experiment(spec: dict, source: str) -> ExperimentSpec:
    where = "experiment"
    _keys(source, where, spec, EXPERIMENT_KEYS)
    kind = spec.get("kind", "step")
    if kind not in ("step", "sine"):
        _fail(source, f"{where}.kind", f"unknown experiment {kind!r} (step or sine)")
    values = {
        k: _number(source, f"{where}.{k}", spec[k]) for k in ("amplitude", "frequency", "horizon", "h") if k in spec
    }
    exp = ExperimentSpec(
        **{
            "kind": kind,
            "velocity_feedback": spec.get("velocity_feedback", "Motor"),
            "horizon": 2.0 if kind == "step" else 4.0,
            **values,
        }
    )
    if exp.velocity_feedback not in ("Motor", "Link"):
        _fail(source, f"{where}.velocity_feedback", f"unknown value {exp.velocity_feedback!r} (Motor or Link)")
    if exp.amplitude == 0.0:
        _fail(source, f"{where}.amplitude", "must be non-zero")
    for k in ("frequency", "horizon", "h"):
        if not getattr(exp, k) > 0.0:
            _fail(source, f"{where}.{k}", f"must be > 0, got {getattr(exp, k)!r}")
    if exp.h > exp.horizon:
        _fail(source, f"{where}.h", f"the step {exp.h!r} is longer than the horizon {exp.horizon!r}")
    if abs(exp.horizon / exp.h - exp.steps) > 1e-6 * exp.steps:
        _fail(source, f"{where}.horizon", f"must be a whole number of steps h ({exp.horizon!r} / {exp.h!r})")
    return exp


def _sampling(spec: dict, source: str) -> Sampling:
    where = "sampling"
    _keys(source, where, spec, SAMPLING_KEYS)
    out = {}
    if "method" in spec:
        if spec["method"] not in ("lhs", "random"):
            _fail(source, f"{where}.method", f"unknown method {spec['method']!r} (lhs or random)")
        out["method"] = spec["method"]
    if "corners" in spec:
        if not isinstance(spec["corners"], bool):
            _fail(source, f"{where}.corners", f"expected true or false, got {spec['corners']!r}")
        out["corners"] = spec["corners"]
    for k in ("seed", "samples", "full_samples", "tune_samples", "full_tune_samples"):
        if k in spec:
            v = _number(source, f"{where}.{k}", spec[k], integer=True)
            if v < 0:
                _fail(source, f"{where}.{k}", f"must be ≥ 0, got {v!r}")
            out[k] = v
    return Sampling(**out)


def from_dict(data: dict, source: str = "<dict>") -> UncertaintySet:
    """The set described by ``data`` (the parsed file), checked."""
    data = _table(source, "top level", data)
    _keys(source, "top level", data, TOP_KEYS)
    params = _table(source, "parameters", data.get("parameters", {}))
    parameters = tuple(_parameter(source, name, spec) for name, spec in params.items())
    fixed = {}
    for name, value in _table(source, "plant", data.get("plant", {})).items():
        _plant_name(source, f"plant.{name}", name)
        if name in params:
            _fail(source, f"plant.{name}", "is also an uncertain parameter")
        fixed[name] = _number(source, f"plant.{name}", value)
        _check_bound(source, f"plant.{name}", name, fixed[name])
    payload = _table(source, "payload", data.get("payload", {}))
    _keys(source, "payload", payload, PAYLOAD_KEYS)
    inertia = payload.get("inertia", "point-mass")
    if inertia not in ("point-mass", "none"):
        _fail(source, "payload.inertia", f"unknown model {inertia!r} (point-mass or none)")
    j_l0 = _number(source, "payload.J_l0", payload.get("J_l0", PLANT["J_l"]))
    if not j_l0 > 0.0:
        _fail(source, "payload.J_l0", f"must be > 0, got {j_l0!r}")
    if inertia == "point-mass" and ("J_l" in params or "J_l" in fixed):
        _fail(
            source,
            "J_l",
            'the link inertia follows the payload (payload.inertia = "point-mass"): '
            'vary payload.J_l0 or set payload.inertia = "none"',
        )
    if len(parameters) > MAX_CORNER_DIMENSIONS and data.get("sampling", {}).get("corners", True):
        _fail(
            source,
            "sampling.corners",
            f"{len(parameters)} parameters have 2^{len(parameters)} corners; set corners = false",
        )
    exp = _experiment(_table(source, "experiment", data.get("experiment", {})), source)
    sampling = _sampling(_table(source, "sampling", data.get("sampling", {})), source)
    return UncertaintySet(parameters, tuple(fixed.items()), inertia, j_l0, exp, sampling, source)


def parse_file(path: str | Path) -> dict:
    """The raw content of a TOML (.toml) or JSON (.json) file; a clear error if it does not parse."""
    path = Path(path)
    if not path.is_file():
        raise UncertaintyError(f"{path}: no such file")
    text = path.read_text(encoding="utf-8")
    try:
        if path.suffix.lower() == ".json":
            return json.loads(text)
        if path.suffix.lower() == ".toml":
            return tomllib.loads(text)
    except (json.JSONDecodeError, tomllib.TOMLDecodeError) as error:
        raise UncertaintyError(f"{path}: does not parse: {error}") from None
    raise UncertaintyError(f"{path}: unknown format {path.suffix!r} (.toml or .json)")


def load(path: str | Path | None = None) -> UncertaintySet:
    """Reads and checks an uncertainty-set file (default: the package's default set)."""
    path = Path(path) if path is not None else DEFAULT_FILE
    return from_dict(parse_file(path), str(path))


__all__ = [
    "DEFAULT_FILE",
    "ExperimentSpec",
    "Parameter",
    "Plant",
    "Sampling",
    "UncertaintyError",
    "UncertaintySet",
    "from_dict",
    "load",
    "parse_file",
]
