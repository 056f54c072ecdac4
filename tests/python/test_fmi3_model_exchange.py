"""Model Exchange of the FMI 3.0 plant editions (dist/fmi3/) through fmpy's CVODE, against the
independent scipy references and the FMI 2.0 edition, on the cases of test_model_exchange.py.
"""

from __future__ import annotations

import fmpy
import numpy as np
import pytest

import test_model_exchange as me_cases
from test_fmi3_editions import DIST, fmi3_path

IDENTIFIER = {"plant": "FlexibleJointPlant", "arm": "FlexibleJointArm2"}


def cvode(path, values, rtol=1e-10):
    return fmpy.simulate_fmu(
        str(path),
        fmi_type="ModelExchange",
        solver="CVode",
        relative_tolerance=rtol,
        stop_time=me_cases.T_END,
        output_interval=1e-3,
        start_values=values,
    )


@pytest.mark.parametrize("which, case, values", me_cases.CASES, ids=[f"{w}-{c}" for w, c, _ in me_cases.CASES])
def test_fmi3_cvode_model_exchange_matches_the_reference_and_fmi2(which, case, values, report):
    three = cvode(fmi3_path(IDENTIFIER[which]), values)
    two = cvode(DIST / f"{IDENTIFIER[which]}.fmu", values)
    np.testing.assert_allclose(three["time"], me_cases.GRID, atol=1e-12)
    states3 = me_cases.states_of(three, which)
    err_ref = me_cases.angle_error(states3, me_cases.reference(which, values), which)
    err_two = float(np.max(np.abs(states3 - me_cases.states_of(two, which))))
    report(f"FMI 3 {which} {case}: CVODE ME vs reference {err_ref:.2e} rad, vs FMI 2 CVODE {err_two:.1e}")
    assert err_ref <= me_cases.CVODE_TOL[which]
    assert err_two == 0.0, "the same derivatives give CVODE the same run"


ARM_CASES = [c for c in me_cases.CASES if c[0] == "arm"]


@pytest.mark.parametrize("which, case, values", ARM_CASES, ids=[c[1] for c in ARM_CASES])
def test_fmi3_arm_through_cvode_is_within_1e_6_rad_at_a_tight_tolerance(which, case, values, report):
    """At rtol 1e-10 CVODE's own error on the stiff arm reaches 1.9e-6 rad (test_model_exchange.py
    shows it shrinks with the tolerance); at rtol 1e-12 the FMI 3 edition is within 1e-6 rad."""
    three = cvode(fmi3_path(IDENTIFIER[which]), values, rtol=1e-12)
    err = me_cases.angle_error(me_cases.states_of(three, which), me_cases.reference(which, values), which)
    report(f"FMI 3 arm {case}: CVODE ME at rtol 1e-12 vs reference {err:.2e} rad")
    assert err <= 1e-6
