"""The thesis' reported figures the stage is compared against (Table 4.1, section 4.3)."""

from __future__ import annotations

# Table 4.1: total SAE and WRMSE (m/s) per configuration and model, in-sample.
TABLE_4_1 = {
    "single": {
        "plume": {"sae": 128.0, "wrmse": 0.210},
        "annular": {"sae": 100.0, "wrmse": 0.152},
        "harmonic": {"sae": 76.1, "wrmse": 0.120},
        "gp": {"sae": 6.14, "wrmse": 0.00607},
    },
    "four": {
        "plume": {"sae": 509.0, "wrmse": 0.419},
        "annular": {"sae": 414.0, "wrmse": 0.367},
        "harmonic": {"sae": 338.0, "wrmse": 0.321},
        "gp": {"sae": 255.0, "wrmse": 0.241},
    },
}

# The settings the thesis selected (section 4.3.2-4.3.3). The four-fan "left pair" is the x = 3.0 m
# pair (fans 0 and 2 of layouts.json), the "right pair" the x = 5.4 m pair (fans 1 and 3).
THESIS_CHOICES = {
    "single": {"loss": "soft_l1", "f_scale": (1.5,), "gamma": (0.05, 0.20, 0.70, 1.5, 2), "kernel": "matern32", "alpha_scale": 1.2},
    "four": {
        "loss": "soft_l1",
        "f_scale": (1.5, 1.0, 1.5, 1.0),
        "gamma": (0.03, 0.10, 0.80, 1.5, 2),
        "kernel": "matern52",
        "alpha_scale": 1.0,
    },
}
