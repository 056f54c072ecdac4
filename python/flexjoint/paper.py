"""Numbers taken from paper 1 (Table 1 plant, Tables 2 and 3 gains) and the project's defaults."""

from __future__ import annotations

# Plant defaults (Table 1; C, m_link, d_link, g as in docs/model.md §1).
PLANT = {"J_m": 0.00143, "J_l": 0.00173, "K": 10.658, "C": 0.0, "m_link": 0.0, "d_link": 0.5, "g": 9.81}

NDC = "NonlinearDamping"
PPI = "CascadePPI"
CONTROLLERS = (NDC, PPI)
SHORT = {NDC: "ndc", PPI: "ppi"}
LABEL = {NDC: "NDC", PPI: "P-PI"}

# The gains each controller's tuner varies, in order (P-PI's kvff only on request).
GAIN_NAMES = {NDC: ("Kp", "Ki", "Kd", "Kn", "beta"), PPI: ("kpp", "kvp", "kvi")}
ALL_GAIN_NAMES = {NDC: ("Kp", "Ki", "Kd", "Kn", "beta"), PPI: ("kpp", "kvp", "kvi", "kvff")}

TABLE_2 = {  # optimised for the step response
    NDC: {"Kp": 11.237, "Ki": 5.503, "Kd": -0.436, "Kn": 0.467, "beta": -50.553},
    PPI: {"kpp": 33.453, "kvp": 0.183, "kvi": 0.432, "kvff": 0.0},
}
TABLE_3 = {  # optimised for the sinusoidal response
    NDC: {"Kp": 10.26, "Ki": 2.09e-8, "Kd": -6.02e-2, "Kn": 8.74e-2, "beta": -299.92},
    PPI: {"kpp": 50.0, "kvp": 0.194, "kvi": 0.0, "kvff": 0.0},
}
PAPER = {"step": TABLE_2, "sine": TABLE_3}
PAPER_TABLE = {"step": "Table 2", "sine": "Table 3"}

# A generic, deliberately modest starting point (not derived from the paper): a soft PI with a
# little damping for the NDC, a slow position loop for the P-PI. Both are stable but sluggish.
GENERIC = {
    NDC: {"Kp": 2.0, "Ki": 0.5, "Kd": 0.05, "Kn": 0.05, "beta": -10.0},
    PPI: {"kpp": 10.0, "kvp": 0.05, "kvi": 0.1, "kvff": 0.0},
}

# Edge lengths of the initial Nelder-Mead simplex: 10 % of |x0| but at least these (scipy's
# default of 5 % leaves a gain that starts near zero, such as Table 3's Ki = 2e-8, stuck there).
SIMPLEX_FLOOR = {
    "Kp": 0.5,
    "Ki": 0.2,
    "Kd": 0.02,
    "Kn": 0.02,
    "beta": 5.0,
    "kpp": 2.0,
    "kvp": 0.01,
    "kvi": 0.05,
    "kvff": 0.1,
}

# The reproduction's gain sets: id → description, in the order of the report's tables.
GAIN_SETS = {
    "paper": "paper's gains",
    "nm-paper": "Nelder-Mead from the paper's gains",
    "nm-generic": "Nelder-Mead from a generic start",
    "nm-paper-stable": "stability-aware Nelder-Mead from the paper's gains",
    "nm-generic-stable": "stability-aware Nelder-Mead from a generic start",
    "nm-paper-stable-kvff": "stability-aware Nelder-Mead from the paper's gains, kvff tuned too",
}
