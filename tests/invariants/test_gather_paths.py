"""The CPU gather (hit lists, vector pair loop, one compiled loop per set of optional
terms; interactions/fluid_rates.hpp, docs/theory/performance.md) gives the same rates
as the direct pair-by-pair walk (the device-code path), to float rounding, for every
combination of optional terms, in 2D and 3D, with walls (Lennard-Jones or dummies), a free surface and clumps."""

import numpy as np
import pytest

import riada

CASES = {
    "basic": {},
    "alpha_vor": {"viscosity": "alpha_vor"},
    "alpha_vor+ucorr": {"viscosity": "alpha_vor", "correction": {"kind": "energy", "coef": 0.3}},
    "delta_sph": {"density_filter": "delta_sph_molteni2009"},
    "tensile": {"tensile_eps": 0.2},
    "shifting+alpha_vor": {"shifting_A": 2.0, "viscosity": "alpha_vor"},
    "damping": {"damping": 2.0},
    "dummy_walls": {"boundary": "dummy_adami2012", "density_filter": "none"},
    "dummy_walls+delta+alpha_vor": {"boundary": "dummy_adami2012", "density_filter": "delta_sph_molteni2009",
                                    "viscosity": "alpha_vor"},
    "fourtakas": {"density_filter": "delta_sph_fourtakas2019"},
    "dummy_walls+fourtakas": {"boundary": "dummy_adami2012", "density_filter": "delta_sph_fourtakas2019"},
    "dummy_walls+fourtakas+dissipation": {"boundary": "dummy_adami2012", "density_filter": "delta_sph_fourtakas2019",
                                          "correction": {"kind": "dissipation", "coef": 0.5}},
    "alpha_vor+dissipation": {"viscosity": "alpha_vor", "correction": {"kind": "dissipation", "coef": 0.5}},
    # delta-SPH together with an extra: the loop compiled with both flags
    "dummy_walls+fourtakas+tensile": {"boundary": "dummy_adami2012", "density_filter": "delta_sph_fourtakas2019",
                                      "tensile_eps": 0.2},
    # continuity with the lagged XSPH correction: alone, with dummies, and with every other flag
    "xsph_continuity": {"xsph_continuity": True},
    "dummy_walls+fourtakas+xsph_continuity": {"boundary": "dummy_adami2012",
                                              "density_filter": "delta_sph_fourtakas2019", "xsph_continuity": True},
    "alpha_vor+dissipation+fourtakas+xsph_continuity": {"viscosity": "alpha_vor", "xsph_continuity": True,
                                                        "density_filter": "delta_sph_fourtakas2019",
                                                        "correction": {"kind": "dissipation", "coef": 0.5}},
    # the kernel-gradient correction (its lagged B): the vector loops are compiled for delta-SPH
    # without alpha_vor (with and without xsph_continuity and an extra); other sets take the direct walk
    "dummy_walls+fourtakas+kernel_correction": {"boundary": "dummy_adami2012", "kernel_correction": True,
                                                "density_filter": "delta_sph_fourtakas2019"},
    "dummy_walls+fourtakas+xsph_continuity+kernel_correction": {
        "boundary": "dummy_adami2012", "density_filter": "delta_sph_fourtakas2019", "xsph_continuity": True,
        "kernel_correction": True},
    "fourtakas+dissipation+xsph_continuity+kernel_correction": {
        "density_filter": "delta_sph_fourtakas2019", "xsph_continuity": True, "kernel_correction": True,
        "correction": {"kind": "dissipation", "coef": 0.5}},
}


def make(dim, **physics):
    return riada.setups.lobovsky_dam_break(H=0.3, dp=0.04 if dim == 3 else 0.02, dim=dim, **physics)


@pytest.fixture(scope="module")
def flowing_state():
    """A dam break a little after release (surface, walls, shear, clumps), per dim."""
    states = {}
    for dim in (2, 3):
        sim = make(dim)
        sim.advance(0.12)
        states[dim] = sim.get_state()
    return states


def flowing(states, dim, **physics):
    sim = make(dim, **physics)
    state = dict(states[dim])
    if "vorticity" in state and state["vorticity"] is None:
        del state["vorticity"]
    sim.set_state(state)
    return sim


def rates(sim, direct):
    s = sim._solver
    s._set_direct_gather(direct)
    before = s._gather_passes
    s.evaluate_rates()
    # the walk asked for is the one that ran (the two could agree bit for bit where a
    # compiler left the vector loop scalar, so the sums themselves cannot tell them apart)
    ran = [after - b for after, b in zip(s._gather_passes, before)]
    assert ran[0 if direct else 1] >= 1 and ran[1 if direct else 0] == 0, ran
    out = {k: np.array(getattr(s, k)(), dtype=np.float64) for k in ("drdt", "dvdt", "drho")}
    if s.vorticity() is not None:
        out["vorticity"] = np.array(s.vorticity(), dtype=np.float64)
    if s.dudt() is not None:  # U_corr's du/dt: eq. 17, or the viscous heating (kind dissipation)
        out["dudt"] = np.array(s.dudt(), dtype=np.float64)
    if s.kernel_correction() is not None:  # B from this gather's L
        out["kernel_correction"] = np.array(s.kernel_correction(), dtype=np.float64)
    s._set_direct_gather(False)
    return out


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("case", sorted(CASES))
def test_vector_gather_equals_direct_walk(flowing_state, dim, case):
    sim = flowing(flowing_state, dim, **CASES[case])
    # alpha_vor (xsph_continuity, kernel_correction): each evaluation takes alpha (XSPH's
    # correction, B) from the one before, so one evaluation first makes both walks see those of this state
    rates(sim, True)
    ref, vec = rates(sim, True), rates(sim, False)
    assert ref.keys() == vec.keys()
    for k in ref:
        scale = np.abs(ref[k]).max()
        assert scale > 0, k
        err = np.abs(vec[k] - ref[k]).max() / scale
        assert err < 2e-5, f"{k}: max difference {err:.2e} of its largest value"
