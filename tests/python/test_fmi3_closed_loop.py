"""Closed loops of each plant with its controller, every controller mode, through fmpy's
FMU3Slave against FMU2Slave: bit-identical for a 2 s run at 1 ms steps, and the time each takes.

The FMUs are wired by name (a controller input named like a plant output is that measurement,
its other inputs are references: the first a 1 rad step, the others 0; a plant input named like
a controller output is that output). This is the coupling of the project's master, written
here with fmpy only: the master's own `--fmi 3` option is another change.
"""

from __future__ import annotations

import pathlib
import time

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

DIST = pathlib.Path(__file__).resolve().parents[2] / "dist"
PAIRS = [("FlexibleJointPlant", "FlexibleJointController"), ("FlexibleJointArm2", "FlexibleJointArm2Controller")]
H, STOP = 1e-3, 2.0


def path(version: int, identifier: str) -> pathlib.Path:
    return DIST / f"{identifier}.fmu" if version == 2 else DIST / "fmi3" / f"{identifier}.fmu"


class Unit:
    def __init__(self, version: int, identifier: str, tmp: pathlib.Path, enums: dict[str, int]):
        self.md = read_model_description(str(path(version, identifier)))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        unzip = extract(str(path(version, identifier)), unzipdir=str(tmp / f"{identifier}-{version}"))
        cls = FMU2Slave if version == 2 else FMU3Slave
        self.version = version
        self.fmu = cls(guid=self.md.guid, unzipDirectory=unzip, modelIdentifier=identifier, instanceName=identifier)
        self.fmu.instantiate()
        for name, value in enums.items():
            (self.fmu.setInteger if version == 2 else self.fmu.setInt64)([self.vr[name]], [value])
        if version == 2:
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
        else:
            self.fmu.enterInitializationMode(startTime=0.0)
        self.fmu.exitInitializationMode()
        self.get = self.fmu.getReal if version == 2 else self.fmu.getFloat64
        self.set = self.fmu.setReal if version == 2 else self.fmu.setFloat64

    def names(self, causality):
        return [v.name for v in self.md.modelVariables if v.causality == causality and v.type in ("Real", "Float64")]

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def closed_loop(version: int, pair, enums, tmp) -> tuple[np.ndarray, float]:
    plant, ctrl = Unit(version, pair[0], tmp, {}), Unit(version, pair[1], tmp, enums)
    p_out = plant.names("output")
    measured = [n for n in ctrl.names("input") if n in p_out]
    references = [n for n in ctrl.names("input") if n not in p_out]
    c_out = ctrl.names("output")
    p_in = [n for n in plant.names("input") if n in c_out]
    vr = lambda unit, names: [unit.vr[n] for n in names]  # noqa: E731
    p_out_vr, m_p, m_c, ref_vr = vr(plant, p_out), vr(plant, measured), vr(ctrl, measured), vr(ctrl, references)
    c_out_vr, p_in_c, p_in_p = vr(ctrl, p_in), vr(ctrl, p_in), vr(plant, p_in)
    ctrl.set(ref_vr, [1.0] + [0.0] * (len(ref_vr) - 1))
    rows = []
    start = time.perf_counter()
    for k in range(round(STOP / H)):
        t = k * H
        ctrl.set(m_c, plant.get(m_p))
        plant.set(p_in_p, ctrl.get(p_in_c))
        plant.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
        ctrl.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
        rows.append(plant.get(p_out_vr) + ctrl.get(c_out_vr))
    elapsed = time.perf_counter() - start
    plant.close()
    ctrl.close()
    return np.array(rows, dtype=np.float64), elapsed


def modes(controller: str) -> list[dict[str, int]]:
    """Every combination of the controller's enumeration items (the single-link controller's
    four modes: NDC, P-PI with motor or link velocity, SMC; the arm's feed-forward terms)."""
    md = read_model_description(str(path(3, controller)))
    combinations: list[dict[str, int]] = [{}]
    for v in (v for v in md.modelVariables if v.type == "Enumeration"):
        items = [int(item.value) for item in v.declaredType.items]
        combinations = [{**c, v.name: item} for c in combinations for item in items]
    return combinations


CASES = [(pair, mode) for pair in PAIRS for mode in modes(pair[1])]
IDS = [p[1] + "-" + "-".join(f"{k}{v}" for k, v in m.items()) for p, m in CASES]


@pytest.mark.parametrize(("pair", "mode"), CASES, ids=IDS)
def test_closed_loop_fmi3_is_bit_identical_to_fmi2(pair, mode, tmp_path, report):
    (two, t2), (three, t3) = (closed_loop(v, pair, mode, tmp_path) for v in (2, 3))
    assert np.isfinite(two).all() and np.abs(two[:, 0]).max() > 0.1, "the loop moves the link"
    assert np.array_equal(two.view(np.uint64), three.view(np.uint64))
    report(f"closed loop {pair[1]} {mode}, 2 s at 1 ms: FMU2Slave {t2:.3f} s, FMU3Slave {t3:.3f} s")


def test_the_single_link_controller_has_four_distinct_modes(tmp_path):
    pair = PAIRS[0]
    runs = {closed_loop(3, pair, mode, tmp_path / str(k))[0].tobytes() for k, mode in enumerate(modes(pair[1]))}
    # NDC and SMC ignore the velocity feedback choice, P-PI has two: four laws.
    assert len(runs) == 4
