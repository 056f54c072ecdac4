"""The gain sets a robust study evaluates or starts from, and their checks.

Built in:

- ``paper``: paper 1's gains for the experiment (Table 2 for the step, Table 3 for the sine), NDC and
  P-PI (paper 2 gives no gains for this plant, so none for the sliding mode);
- ``nominal-tuned``: the reproduction's best verified-stable tuned gains per controller for the
  experiment, read from its ``results/summary.json`` (skipped, with a note, when that file is not
  there: run ``python -m flexjoint reproduce`` first, as scripts/run.sh does);
- ``sliding-study``: the sliding mode with the FMU's default gains and the boundary layer φ = 1 rad/s
  of paper 2's study (flexjoint.paper2), instead of the chattering pure switching law.

A gains file (TOML or JSON) adds sets of its own, one table each::

    [stiff-ndc]
    controller = "ndc"        # ndc, ppi, smc or the FMU's mode name
    Kp = 9.0                  # the mode's gains; the ones not given keep the FMU's defaults
    Ki = 2.0
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

from ..paper import NDC, PAPER, PPI
from . import linear
from .uncertainty import UncertaintyError, parse_file

BUILT_IN = ("paper", "nominal-tuned", "sliding-study")
SLIDING_STUDY_PHI = 1.0


class GainError(ValueError):
    """A bad gain set, controller mode or gains file."""


@dataclass(frozen=True)
class GainSet:
    name: str
    controller: str
    gains: dict
    source: str

    def full(self) -> dict:
        return linear.full_gains(self.controller, self.gains)


def fmu_modes(controller_fmu: str | Path) -> tuple[str, ...]:
    """The items of the controller FMU's ``mode`` enumeration (from its model description)."""
    from fmpy import read_model_description

    md = read_model_description(str(controller_fmu))
    mode = next((v for v in md.modelVariables if v.name == "mode"), None)
    if mode is None or mode.declaredType is None:
        raise GainError(f"{controller_fmu}: the controller FMU has no mode enumeration")
    return tuple(item.name for item in mode.declaredType.items)


def _mode(text, have: tuple[str, ...], where: str = "", short_names: bool = False) -> str:
    """The FMU mode name of a controller name, which the FMU must have (``have``) and this study must
    have a linear model of; the errors start with ``where`` (a gains file's table) when given."""
    mode = linear.mode_name(str(text))
    if mode not in have:
        hint = f"; short names {', '.join(sorted(set(linear.SHORT.values())))}" if short_names else ""
        prefix = f"{where}: " if where else ""
        raise GainError(
            f"{prefix}controller {text!r}: the controller FMU has no such mode (it has {', '.join(have)}{hint})"
        )
    if mode not in linear.MODES:
        raise GainError(f"{where or f'controller {text!r}'}: the robust study has no linear model of mode {mode!r}")
    return mode


def check_modes(names: list[str], controller_fmu: str | Path) -> tuple[str, ...]:
    """The FMU mode names for these controller names; a clear error for one the FMU does not have
    (or one this study has no linear model of)."""
    have = fmu_modes(controller_fmu)
    out = []
    for text in names:
        mode = _mode(text, have, short_names=True)
        if mode not in out:
            out.append(mode)
    if not out:
        raise GainError("no controller mode given")
    return tuple(out)


def check_gains(name: str, controller: str, gains: dict, where: str) -> dict:
    allowed = linear.ALL_GAINS[controller]
    out = {}
    for k, v in gains.items():
        if k not in allowed:
            raise GainError(f"{where}: {k!r} is not a gain of {controller} (its gains: {', '.join(allowed)})")
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise GainError(f"{where}: {k} must be a finite number, got {v!r}")
        out[k] = float(v)
    g = linear.full_gains(controller, out)
    if controller == linear.SMC and not g["kv_s"] > 0.0:
        raise GainError(f"{where}: kv_s must be > 0 (the surface is s = (kp_s/kv_s) e + ė)")
    for k in ("gamma0", "gamma1", "gamma2", "phi", "K2"):
        if controller == linear.SMC and g[k] < 0.0:
            raise GainError(f"{where}: {k} must be ≥ 0")
    return out


def built_in(name: str, kind: str, nominal_from: str | Path | None) -> tuple[list[GainSet], str | None]:
    """The built-in set's gain sets (one per controller it has) and a note when it has none."""
    if name == "paper":
        table = {"step": "Table 2", "sine": "Table 3"}[kind]
        return [GainSet("paper", c, dict(PAPER[kind][c]), f"paper 1, {table}") for c in (NDC, PPI)], None
    if name == "sliding-study":
        return [
            GainSet(
                "sliding-study",
                linear.SMC,
                {**linear.FMU_DEFAULTS[linear.SMC], "phi": SLIDING_STUDY_PHI},
                "FMU defaults with the sliding study's boundary layer φ = 1 rad/s",
            )
        ], None
    if name == "nominal-tuned":
        path = Path(nominal_from) if nominal_from else None
        if path is None or not path.is_file():
            return [], (f"no nominal tuned gains: {path} is not there (run `python -m flexjoint reproduce` first)")
        from ..report import best_stable

        try:
            rows = json.loads(path.read_text())
        except (OSError, json.JSONDecodeError) as error:
            raise GainError(f"{path}: cannot read the reproduction's summary ({error})") from None
        out = []
        for c in (NDC, PPI):
            best = best_stable(rows, kind, c)
            if best is not None:
                gains = {k: v for k, v in best["gains"].items() if k in linear.ALL_GAINS[c]}
                out.append(
                    GainSet("nominal-tuned", c, gains, f"{path.name}: {best['gain_set']} (SSE {best['sse']:.4g})")
                )
        return out, None if out else f"{path} has no stable tuned gain set for the {kind} experiment"
    raise GainError(f"unknown gain set {name!r} (built in: {', '.join(BUILT_IN)}; or give a gains file)")


def from_file(path: str | Path, controller_fmu: str | Path) -> list[GainSet]:
    try:
        data = parse_file(path)
    except UncertaintyError as error:
        raise GainError(str(error)) from None
    if not isinstance(data, dict) or not data:
        raise GainError(f"{path}: expected one table per gain set")
    modes = fmu_modes(controller_fmu)
    out = []
    for name, spec in data.items():
        where = f"{path}: {name}"
        if not isinstance(spec, dict) or "controller" not in spec:
            raise GainError(f'{where}: expected a table with controller = "ndc" | "ppi" | "smc" and gains')
        if name in BUILT_IN or name.startswith("robust-"):
            raise GainError(f"{where}: the name {name!r} is reserved")
        mode = _mode(spec["controller"], modes, where)
        gains = check_gains(name, mode, {k: v for k, v in spec.items() if k != "controller"}, where)
        out.append(GainSet(name, mode, gains, str(path)))
    return out


def resolve(
    names: list[str], controllers: tuple[str, ...], kind: str, nominal_from, gains_file, controller_fmu
) -> tuple[list[GainSet], list[str]]:
    """The gain sets named (built-in names, and every set of the gains file), restricted to the
    controllers asked for; the notes on sets that were not available."""
    out, notes = [], []
    for name in names:
        sets, note = built_in(name, kind, nominal_from)
        out += [s for s in sets if s.controller in controllers]
        if note:
            notes.append(note)
    if gains_file:
        out += [s for s in from_file(gains_file, controller_fmu) if s.controller in controllers]
    return out, notes


__all__ = [
    "BUILT_IN",
    "GainError",
    "GainSet",
    "built_in",
    "check_gains",
    "check_modes",
    "fmu_modes",
    "from_file",
    "resolve",
]
