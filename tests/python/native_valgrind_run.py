"""A short native-engine session for memcheck (run by test_native_engine.py under valgrind).

Every path of the native loop once, with the real FMUs loaded by fmpy: a single-link run, a run
the plant's integrator ends (FmuError) and the next one, a refused wiring and a refused buffer,
and a 2-link run whose divergence check (the callback into Python) stops it.
Prints "native session done" at the end.
"""

from __future__ import annotations

import math
import sys

import numpy as np

from flexjoint import ClosedLoop, FmuError, Step
from flexjoint.arm2 import Arm2Loop, CosineRise
from flexjoint.native import NativeLoop, WiringRefused

plant_fmu, controller_fmu, arm_fmu, arm_controller_fmu = sys.argv[1:5]

with ClosedLoop(plant_fmu, controller_fmu, engine="native") as loop:
    assert loop.engine == "native"
    loop.configure(controller={"mode": "NonlinearDamping"})
    gains = {"Kp": 11.237, "Ki": 5.503, "Kd": -0.436, "Kn": 0.467, "beta": -50.553}
    first = loop.simulate(Step(1.0), 0.3, 1e-3, gains)
    try:
        loop.simulate(Step(1.0), 1.0, 1e-3, {**gains, "Kd": -5.0})
        raise AssertionError("the diverging run did not fail")
    except FmuError as error:
        assert error.function == "fmi2DoStep" and loop.failed_at is not None
    again = loop.simulate(Step(1.0), 0.3, 1e-3, gains)
    assert again.theta_l.tobytes() == first.theta_l.tobytes()

    refused = NativeLoop((loop.plant, loop.controller), [("set", 0, ("theta_l",), 0)], row_ops=1, row_len=8)
    try:
        refused.run(np.zeros((3, 8)), np.arange(3.0), np.ones(2))
        raise AssertionError("a set of an output was not refused")
    except WiringRefused:
        pass
    try:
        loop.cosim.native_loop().run(np.zeros((3, 7)), np.arange(3.0), np.ones(2))
        raise AssertionError("a short row was not refused")
    except WiringRefused:
        pass

with Arm2Loop(arm_fmu, arm_controller_fmu, engine="native") as arm:
    arm.configure()
    smooth = {"kp": 100.0, "kv": 10.0, "gamma0": 1.0, "gamma1": 0.5, "gamma2": 0.2, "phi": 1.0, "K2": 20.0}
    reference = CosineRise(q0=(-math.pi / 2, 0.0), amplitude=(0.6, 0.4))
    ok = arm.simulate(reference, 0.05, 1e-4, smooth, check_every=50)
    assert not ok.diverged
    stopped = arm.simulate(reference, 0.3, 1e-4, {**smooth, "K2": 0.0}, check_every=50)
    assert stopped.diverged, "K2 = 0 diverges"

print("native session done")
