"""Presets: named sets of physics defaults a case starts from (SPEC §1).

``riada`` is riada's own defaults (`PhysicsParams`) with the wall model and density
filter that won the wall-model table (validation/README.md, session 13): dummy walls
(Adami et al. 2012) with the delta-SPH of Fourtakas et al. (2019), against the paper's
Lennard-Jones walls with the sigma clip and mDBC, and (session 22) continuity moved by the
XSPH velocity (`xsph_continuity`, docs/theory/xsph.md), which keeps the fluid's volume that
plain XSPH loses (validation/README.md, "XSPH in the wall-model table"), and densities
remapped at constant pressure when cs changes (`cs_keep_pressure`, docs/theory/eos.md), so
that the sound speed's rise from cs_min puts no energy into a column compressed at cs_min
(the demo's E/E0 1.031 -> 1.000 in its first second). STL walls have no
dummy layers: a case with an STL wall keeps the Lennard-Jones walls and the clip
(`preset_values`), as before session 13. ``paper`` reproduces the
reference paper's settings: alpha = 0.01, Lennard-Jones walls D = 5, p1 = 4, p2 = 2,
r0 = dp - 0.1 mm, the sigma clip on, C_cv = 1.5, C_f = 0.3, plain XSPH and none of riada's
additional time-step limits (C_lj = C_ac = 0). The paper's C_cv = 1.5 is unstable in
riada's still-water test (docs/theory/time_step.md): the preset is there to compare
against the paper, not as a recommendation. A key the case sets itself always wins.
"""

from __future__ import annotations

PRESETS: dict[str, dict] = {
    "riada": {"boundary": "dummy_adami2012", "density_filter": "delta_sph_fourtakas2019", "xsph_continuity": True,
              "cs_keep_pressure": True},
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
        "xsph_continuity": False,
        "C_cv": 1.5,
        "C_f": 0.3,
        "C_lj": 0.0,
        "C_ac": 0.0,
        "tensile_eps": 0.0,
        "shifting_A": 0.0,
    },
}

# the riada preset's walls need dummy layers, which only tanks and solid boxes have
_NEEDS_DUMMIES = ("boundary", "density_filter")


def preset_values(name: str, case: dict) -> dict:
    """The physics defaults of preset `name` for the case (a raw case table): the riada
    preset keeps the Lennard-Jones walls and the sigma clip when the case has an STL wall."""
    values = dict(PRESETS[name])
    walls = case.get("walls")
    if name == "riada" and isinstance(walls, list) and any(isinstance(w, dict) and w.get("kind") == "stl"
                                                           for w in walls):
        for k in _NEEDS_DUMMIES:
            values.pop(k, None)
    return values

