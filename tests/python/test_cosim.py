"""The engine's wiring (flexjoint.cosim): the row layout and the calls it computes from the names.

The trajectories themselves are checked by test_closed_loop.py, test_arm2_closed_loop.py and, engine
against engine, by test_native_engine.py; here only the bookkeeping, without FMUs.
"""

from __future__ import annotations

import pytest

from flexjoint.cosim import ARM2, CONTROLLER, PLANT, SINGLE_LINK, Op, Wiring


def test_single_link_layout_is_the_one_the_master_had_by_hand():
    layout = SINGLE_LINK.layout()
    assert layout.row_len == 8 and layout.row_ops == 3
    assert SINGLE_LINK.columns == ("theta_ref", "omega_ref", "theta_l", "omega_l", "omega_m", "theta_m", "tau_m")
    assert layout.ops == (
        Op("get", PLANT, ("theta_l", "omega_l", "omega_m", "theta_m"), 2),
        Op("set", CONTROLLER, ("theta_ref", "omega_ref", "theta_l", "omega_l", "omega_m"), 0),
        Op("get", CONTROLLER, ("tau_m",), 6),
        Op("set", PLANT, ("tau_m",), 6),
    )


def test_arm_layout_is_the_one_the_master_had_by_hand():
    layout = ARM2.layout()
    assert layout.row_len == 16
    measured = ("q1", "q2", "dq1", "dq2", "dtheta1", "dtheta2")
    assert layout.ops == (
        Op("get", PLANT, (*measured, "theta1", "theta2"), 6),
        Op("set", CONTROLLER, ("q_ref1", "q_ref2", "dq_ref1", "dq_ref2", "ddq_ref1", "ddq_ref2", *measured), 0),
        Op("get", CONTROLLER, ("tau_m1", "tau_m2"), 14),
        Op("set", PLANT, ("tau_m1", "tau_m2"), 14),
    )
    assert layout.span("theta1", "theta2") == slice(12, 14)
    assert layout.span("dq1", "dq2", "dtheta1", "dtheta2") == slice(8, 12)
    with pytest.raises(ValueError, match="not adjacent"):
        layout.span("q1", "dq1")


def test_connections_may_name_their_two_ends_differently():
    """As an SSP connection does: the plant's y feeds the controller's y_measured."""
    wiring = Wiring(reference=("r",), measured=(("y", "y_measured"), "v"), command=(("u", "u_applied"),))
    assert wiring.measured == (("y", "y_measured"), ("v", "v")) and wiring.command == (("u", "u_applied"),)
    assert wiring.columns == ("r", "y", "v", "u")
    get_plant, set_controller, get_controller, set_plant = wiring.layout().ops
    assert (get_plant.names, set_controller.names) == (("y", "v"), ("r", "y_measured", "v"))
    assert (get_controller.names, set_plant.names, set_plant.column) == (("u",), ("u_applied",), 3)
    assert wiring.layout().row_len == 8


def test_an_incomplete_or_ambiguous_wiring_is_refused():
    with pytest.raises(ValueError, match="at least one measured and one command"):
        Wiring(reference=("r",), measured=(), command=("u",))
    with pytest.raises(ValueError, match="at least one measured and one command"):
        Wiring(reference=("r",), measured=("y",), command=())
    with pytest.raises(ValueError, match="not unique"):
        Wiring(reference=("y",), measured=("y",), command=("u",))
