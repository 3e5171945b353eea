"""Presets: named sets of physics defaults a case starts from (SPEC §1).

``riada`` is riada's own defaults (`PhysicsParams`). ``paper`` reproduces the
reference paper's settings: alpha = 0.01, Lennard-Jones walls D = 5, p1 = 4, p2 = 2,
r0 = dp - 0.1 mm, the sigma clip on, C_cv = 1.5, C_f = 0.3, plain XSPH and none of riada's
additional time-step limits (C_lj = C_ac = 0). The paper's C_cv = 1.5 is unstable in
riada's still-water test (docs/theory/time_step.md): the preset is there to compare
against the paper, not as a recommendation. A key the case sets itself always wins.
"""

from __future__ import annotations

PRESETS: dict[str, dict] = {
    "riada": {},
    "paper": {
        "alpha": 0.01,
        "beta": 0.0,
        "lj_D": 5.0,
        "lj_p1": 4,
        "lj_p2": 2,
        "lj_r0": None,  # dp - 0.1 mm
        "density_filter": "sigma_clip",
        "xsph_eps": 0.5,
        "xsph_bounded": False,
        "C_cv": 1.5,
        "C_f": 0.3,
        "C_lj": 0.0,
        "C_ac": 0.0,
        "tensile_eps": 0.0,
        "shifting_A": 0.0,
    },
}
