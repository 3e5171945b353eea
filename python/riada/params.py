"""Typed solver parameters (SPEC §1), validated by pydantic and handed to the C++ core.

Every field has one documented default; the ones without a sane default (``dp``,
``cs_min``) are required. Names follow the paper (``dp``, ``rho0``, ``cs``, ``h``).
"""

from __future__ import annotations

import types
import typing
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

DensityFilterName = Literal["none", "sigma_clip", "delta_sph_molteni2009", "delta_sph_fourtakas2019"]
KernelName = Literal["wendland_c2", "cubic_spline"]


def _accepts_bool(annotation) -> bool:
    if annotation is bool:
        return True
    return any(_accepts_bool(a) for a in typing.get_args(annotation) if a is not Ellipsis)


def _takes_numbers(annotation) -> bool:
    if annotation in (float, int):
        return True
    return any(_takes_numbers(a) for a in typing.get_args(annotation) if a is not Ellipsis)


def _holds_bool(value) -> bool:
    return isinstance(value, bool) or (isinstance(value, (list, tuple)) and any(isinstance(v, bool) for v in value))


class Model(BaseModel):
    """The base of every parameter and case-file model: unknown keys are errors, every
    number is finite, and true/false is accepted only where the key is an on/off switch
    (pydantic would read true as 1.0 for a coefficient)."""

    model_config = ConfigDict(extra="forbid", validate_assignment=True, allow_inf_nan=False)

    @model_validator(mode="before")
    @classmethod
    def _no_bools_for_numbers(cls, data):
        if isinstance(data, dict):
            for name, field in cls.model_fields.items():
                if (name in data and _holds_bool(data[name]) and _takes_numbers(field.annotation)
                        and not _accepts_bool(field.annotation)):
                    raise ValueError(f"{name}: expected a number, got {str(data[name]).lower()} "
                                     "(true/false is for on/off keys)")
        return data


class AlphaVorParams(Model):
    """alpha_vor: Monaghan's alpha per particle from its vorticity (paper eqs. 10-14, SPEC §2,
    docs/theory/alpha_vor.md): omega_min/max = c_min/c_max dp^exponent; alpha = alpha_low
    below omega_min, slope dp (omega - omega_min) between, dp omega_max above."""

    c_min: float = Field(0.02, ge=0, description="alpha_vor: omega_min = c_min dp^exponent (1/s, dp in m), paper eq. 10")
    c_max: float = Field(0.03, ge=0, description="alpha_vor: omega_max = c_max dp^exponent, paper eq. 11")
    exponent: float = Field(-1.7, description="alpha_vor: exponent of dp in the thresholds")
    alpha_low: float = Field(0.001, ge=0, description="alpha_vor: alpha below omega_min, paper eq. 12")
    slope: float = Field(3.0, ge=0, description="alpha_vor: alpha = slope dp (omega - omega_min) between the "
                         "thresholds, paper eq. 13")

    @model_validator(mode="after")
    def _order(self) -> "AlphaVorParams":
        if self.c_max < self.c_min:
            raise ValueError(f"c_max ({self.c_max}) must not be below c_min ({self.c_min})")
        return self


class CorrectionParams(Model):
    """Thermodynamic correction U_corr (paper eqs. 15-18, SPEC §3, docs/theory/ucorr.md)."""

    kind: Literal["none", "paper", "energy", "dissipation", "loss"] = Field(
        "none", description="U_corr: 'paper' = eq. 18, dv = coef sqrt(du/dt dt / rho) along v (paper units); "
        "'energy' = |v'|^2 = |v|^2 + 2 coef du/dt dt (coef = fraction of the compression work returned); "
        "'dissipation' = the fraction coef of the heat the artificial viscosity made in the step handed back to "
        "the whole flow, every velocity scaled by one factor (docs/theory/ucorr.md); 'loss' = the fraction coef "
        "of all the energy the fluid has lost (the fall of E_kin + E_pot + E_wall over each step, summed since "
        "t = 0) handed back the same way; 'none' = off")
    coef: float = Field(0.0, ge=0, description="U_corr coefficient: C_ucorr (paper), C_E (energy), C_D "
                        "(dissipation) or C_L (loss)")
    v_floor: float = Field(1e-6, ge=0, description="U_corr: below this speed (m/s) a particle has no direction "
                           "to add kinetic energy along, and is left as it is")
    bounded: bool = Field(
        True, description="U_corr 'dissipation' and 'loss': never hand back more than keeps E_kin + E_pot of the fluid at or "
        "below E0, its value when the first corrected step began (a closed tank gives the fluid no energy; the "
        "energy kept back is the time series' e_withheld). Off = unbounded, as in session 14-15's runs. The "
        "other kinds are never bounded")


class PhysicsParams(Model):
    """Physical and numerical parameters of the WCSPH engine (SI units)."""

    dp: float = Field(gt=0, description="initial particle spacing (m)")
    h_factor: float = Field(1.3, gt=0.5, le=3.0, description="smoothing length h = h_factor * dp")
    rho0: float = Field(1000.0, gt=0, description="reference density (kg/m^3)")
    gamma: float = Field(7.0, ge=1, description="Tait exponent")
    cs_min: float = Field(gt=0, description="lower bound of the sound speed (m/s); paper: 7 for H30, 10 for H60")
    cs_factor: float = Field(10.0, gt=0, description="cs = max(cs_factor * max|v|, cs_min) (paper eq. 7 text)")
    cs_keep_pressure: bool = Field(
        False, description="when cs changes between steps, remap the densities so that every pressure is "
        "unchanged (no pressure jump from a stiffer or softer EOS); off = the paper (docs/theory/eos.md)")
    alpha: float = Field(0.01, ge=0, description="Monaghan (1994) artificial viscosity alpha (viscosity = 'constant')")
    viscosity: Literal["constant", "alpha_vor"] = Field(
        "constant", description="artificial viscosity coefficient: 'constant' alpha, or 'alpha_vor' (per particle "
        "from its vorticity, paper eqs. 10-14)")
    nu: float = Field(0.0, ge=0, le=1.0, description="kinematic viscosity (m^2/s) of the laminar viscous term "
                      "(Morris et al. 1997; water 1e-6), beside the artificial one; 0: off. Dummy walls are "
                      "no-slip for it; the time step keeps dt <= 0.125 h^2 / nu")
    alpha_vor: AlphaVorParams = Field(default_factory=AlphaVorParams, description="alpha_vor constants")
    correction: CorrectionParams = Field(default_factory=CorrectionParams,
                                         description="thermodynamic correction U_corr (paper eq. 18)")
    beta: float = Field(0.0, ge=0, description="Monaghan (1994) quadratic viscosity beta")
    eta2_factor: float = Field(0.01, gt=0, description="eta^2 = eta2_factor * h^2 in mu_ab")
    xsph_eps: float = Field(0.5, ge=0, le=1, description="XSPH epsilon")
    xsph_bounded: bool = Field(
        True, description="bound XSPH so that a particle's own velocity keeps at least 1 - xsph_eps of its "
        "motion next to clumped neighbours (the correction divided by sum (m/rhobar) W where that exceeds 1; "
        "nothing changes where the kernel sum is regular); riada's addition against phantom velocities and "
        "the wall bursts they set off, False = the paper (docs/theory/xsph.md)")
    xsph_continuity: bool = Field(
        False, description="move the density with the velocity the particles move with: continuity sums "
        "(v_ab + dv^_a - dv^_b) . grad W, dv^ = XSPH's correction of the previous gather (one stage behind), "
        "so the density records the XSPH motion and the fluid keeps its volume; False = the paper, continuity "
        "with the momentum velocity v (docs/theory/xsph.md)")
    kernel_correction: bool = Field(
        False, description="kernel-gradient correction of the pressure term (Bonet & Lok 1999, symmetric "
        "form): momentum sums m (P_a B_a + P_b B_b) grad W, B_a the inverse of the moment matrix "
        "sum_b V_b (r_b - r_a) (x) grad_a W_ab of the previous gather (one stage behind; the identity where "
        "the support is truncated, see kernel_correction_lo), so that the discrete pressure gradient is exact "
        "for a linear pressure and a column at rest balances gravity at rho0 g; continuity, viscosity and "
        "delta-SPH stay uncorrected (a corrected continuity loses the fluid's volume). About 0.8 of the "
        "throughput on the CPU; False = the paper (docs/theory/kernel_correction.md)")
    kernel_correction_lo: float = Field(
        0.8, ge=0, le=1, description="kernel_correction's blend toward the uncorrected gradient where the support is "
        "truncated: with g = det(L)^(1/dim), the geometric mean of the moment matrix's eigenvalues (0.974 "
        "inside the fluid at h = 1.3 dp, about 0.49 on a flat free surface), B = I for g <= lo")
    kernel_correction_hi: float = Field(
        0.95, ge=0, le=1, description="... and B = L^-1 for g >= hi, linear in between (hi > lo)")
    gravity: tuple[float, ...] = Field((0.0, 0.0, -9.81), description="gravity vector (m/s^2), 2 or 3 components; in a case file the default follows dim")
    kernel: KernelName = Field("wendland_c2", description="smoothing kernel")
    boundary: Literal["lennard_jones", "dummy_adami2012", "mdbc_english2022"] = Field(
        "lennard_jones", description="wall model: 'lennard_jones' = the paper's repulsive wall particles (eq. 6), "
        "which take no part in the density or pressure sums; 'dummy_adami2012' = layers of dummy particles "
        "behind every tank and box face that enter continuity and momentum with the pressure the fluid "
        "extrapolates to them (Adami, Hu & Adams 2012), so that the fluid next to a wall keeps its kernel "
        "support and wall pressures are those of the fluid; the Lennard-Jones force then only acts as a "
        "backstop within r0 = dp/2 of the wall particles, where no fluid comes unless it is punching "
        "through; 'mdbc_english2022' = the same dummy layers with the density of mDBC (English et al. 2022, "
        "DualSPHysics' default): each dummy takes the density the fluid around its ghost node (its mirror "
        "image across the boundary, dp/2 off the face) has there, continued linearly to the dummy by the "
        "corrected gradient (docs/theory/walls.md)")
    dummy_layers: int | None = Field(
        None, ge=1, le=8, description="dummy walls: lattice layers behind each face, the face's own plane "
        "included; default ceil(2h/dp - 1), enough for the first fluid layer (one dp off the face)")
    dummy_p_min: float = Field(
        0.0, description="dummy walls: floor of the wall pressure p_w (Pa), at most 0; 0 = a wall never pulls on the fluid")
    lj_D: float = Field(5.0, ge=0, description="Lennard-Jones wall strength D (m^2/s^2), paper eq. 6")
    lj_p1: int = Field(4, ge=1, description="Lennard-Jones exponent p1")
    lj_p2: int = Field(2, ge=1, description="Lennard-Jones exponent p2")
    lj_r0: float | None = Field(None, gt=0, description="Lennard-Jones cut-off r0 (m); default dp - 0.1 mm, or dp/2 "
                                "next to dummy walls (boundary = 'dummy_adami2012': a backstop)")
    density_filter: DensityFilterName = Field(
        "sigma_clip", description="density treatment: 'sigma_clip' (the paper's), 'delta_sph_molteni2009' "
        "(density diffusion), 'delta_sph_fourtakas2019' (the same without its hydrostatic part, so that water "
        "at rest is not diffused: the choice for dummy walls), 'none' (docs/theory/density_filter.md)")
    sigma_k: float = Field(2.0, gt=0, description="sigma clip: densities clipped to mean +- sigma_k * std")
    delta: float = Field(0.1, ge=0, description="delta-SPH coefficient (Molteni & Colagrossi 2009)")
    C_cv: float = Field(
        1.0, gt=0,
        description="time step: coefficient of the sound-speed limit (eq. 9); the paper's 1.5 is unstable "
        "here (docs/theory/time_step.md), 1.0 is the nearest stable value",
    )
    C_f: float = Field(0.3, gt=0, description="time step: coefficient of the force limit (eq. 9)")
    C_lj: float = Field(
        1.0, ge=0,
        description="time step: coefficient of the wall-spring limit C_lj / sqrt(max Lennard-Jones stiffness), "
        "riada's addition (docs/theory/time_step.md); 0 = off, as in the paper",
    )
    C_ac: float = Field(
        1.0, ge=0,
        description="time step: coefficient of the local acoustic limit C_ac / (cs |sum_b m grad W_ab| / rho_a), "
        "riada's addition against clumped or surface particles (docs/theory/time_step.md); 0 = off, as in the paper",
    )
    dt_min: float = Field(1e-7, gt=0, description="a time step below this stops the run (collapse)")
    cell_factor: float = Field(1.0, ge=1.0, description="neighbour cell size = cell_factor * 2h")
    tensile_eps: float = Field(
        0.0, ge=0, le=1,
        description="Monaghan (2000) artificial pressure against the tensile instability "
        "(R = eps |p|/rho^2 where p < 0, times (W/W(dp))^4); 0 = off, as in the paper. "
        "Experimental: see docs/theory/clumping.md before using it",
    )
    shifting_A: float = Field(
        0.0, ge=0, le=10,
        description="particle shifting (Lind et al. 2012, Skillen et al. 2013): dr = -A h |v| dt grad C once per "
        "step, none at free surfaces; 0 = off, as in the paper (docs/theory/shifting.md)",
    )
    shifting_R: float = Field(0.2, ge=0, description="particle shifting: anti-clumping term R of grad C")
    shifting_fs: float | None = Field(
        None, gt=0,
        description="particle shifting: div r below this marks a free surface (not shifted); default 2.75 in 3D, 1.5 in 2D",
    )
    shifting_isolated: float | None = Field(
        None, gt=0,
        description="particle shifting: div r below this marks a splash particle (not shifted); default 1.0 in 3D, 0.7 in 2D",
    )
    shifting_max: float = Field(0.1, ge=0, le=0.5, description="particle shifting: largest shift per step, in dp")
    damping: float = Field(0.0, ge=0, description="dynamic relaxation dv/dt -= damping * v (1/s); settling only")

    @model_validator(mode="after")
    def _check(self) -> "PhysicsParams":
        if len(self.gravity) not in (2, 3):
            raise ValueError("gravity must have 2 or 3 components")
        if self.lj_p1 <= self.lj_p2:
            raise ValueError(f"lj_p1 ({self.lj_p1}) must exceed lj_p2 ({self.lj_p2}) for a repulsive wall")
        if self.dummy_p_min > 0:
            raise ValueError(
                f"dummy_p_min = {self.dummy_p_min:g} Pa: a positive floor of the wall pressure makes every dummy push "
                "on the fluid near it even where no water presses on the wall, which puts energy into the flow (a 2D "
                "dam break at 10 kPa reached 1.23 E0); use 0 (a wall that never pulls) or a negative value")
        if self.uses_dummies and self.density_filter == "sigma_clip":
            raise ValueError(
                f"boundary = {self.boundary!r} does not go with density_filter = 'sigma_clip': the clip caps every "
                "density at mean + sigma_k std, so a wall impact cannot build the pressure that stops the jet, and "
                "the dummies let it through (H30 dam break, dp = 0.02 m: 33 particles through the far wall by "
                "t = 1.1 s). Use density_filter = 'delta_sph_fourtakas2019' (or 'delta_sph_molteni2009', 'none') with dummy walls, "
                "or boundary = 'lennard_jones' to keep the clip (the riada preset's walls are dummies) "
                "(docs/theory/walls.md)")
        if self.kernel_correction_hi <= self.kernel_correction_lo:
            raise ValueError(f"kernel_correction_hi ({self.kernel_correction_hi}) must exceed kernel_correction_lo "
                             f"({self.kernel_correction_lo}): B blends from I at lo to L^-1 at hi")
        r0 = self.resolved_lj_r0
        if r0 <= 0 or r0 > 2 * self.h:
            raise ValueError(f"lj_r0 = {r0} m must lie in (0, 2h = {2 * self.h} m]")
        return self

    @property
    def uses_dummies(self) -> bool:
        """The wall model fills the solids behind the walls with dummy particles (every
        model but the paper's Lennard-Jones walls)."""
        return self.boundary != "lennard_jones"

    @property
    def h(self) -> float:
        return self.h_factor * self.dp

    @property
    def resolved_dummy_layers(self) -> int:
        import math

        return self.dummy_layers if self.dummy_layers is not None else max(1, math.ceil(2 * self.h_factor - 1 - 1e-9))

    @property
    def resolved_lj_r0(self) -> float:
        """r0 of the Lennard-Jones force: dp - 0.1 mm (the paper's) next to Lennard-Jones walls;
        next to dummy walls a backstop at dp/2, the effective wall (walls.md)."""
        if self.lj_r0 is not None:
            return self.lj_r0
        return 0.5 * self.dp if self.uses_dummies else self.dp - 1e-4

    def engine_values(self, dim: int) -> dict:
        """Every physics key under the engine's name for it (a nested key joined by '_':
        alpha_vor.c_min -> alpha_vor_c_min), with the defaults that depend on the run
        resolved (lj_r0, shifting_fs, shifting_isolated, gravity padded to 3 components).
        `kernel` picks the compiled engine and `dummy_layers` the particle builder: they
        are not engine parameters."""
        out = {}
        for name in type(self).model_fields:
            value = getattr(self, name)
            if isinstance(value, BaseModel):
                out.update({f"{name}_{k}": v for k, v in value.model_dump().items()})
            elif name not in ENGINE_EXCLUDED:
                out[name] = value
        out["lj_r0"] = self.resolved_lj_r0
        if self.shifting_fs is None:
            out["shifting_fs"] = 2.75 if dim == 3 else 1.5
        if self.shifting_isolated is None:
            out["shifting_isolated"] = 1.0 if dim == 3 else 0.7
        out["gravity"] = list(self.gravity) + [0.0] * (3 - dim)
        return out

    def to_core(self, dim: int, domain_lo, domain_hi):
        """The C++ SolverParams for a run in `dim` dimensions over the box [lo, hi): every
        engine field copied by name from `engine_values`, named options as C++ enums."""
        from . import _core

        if len(self.gravity) != dim:
            raise ValueError(f"gravity has {len(self.gravity)} components but the run is {dim}D")
        values = self.engine_values(dim)
        p = _core.SolverParams()
        for name in _core.SolverParams.physics_fields:
            v = values[name]
            if isinstance(v, str):  # a named option: the C++ enum of the same values
                v = getattr(type(getattr(p, name)), v)
            setattr(p, name, v)
        p.domain_lo = list(map(float, domain_lo)) + [0.0] * (3 - dim)
        p.domain_hi = list(map(float, domain_hi)) + [1.0] * (3 - dim)
        return p


# schema keys that are not engine parameters: the compiled variant, the particle builder
ENGINE_EXCLUDED = {"kernel": "selects the compiled engine (riada._core.<backend>.Solver<dim>D_<kernel>)",
                   "dummy_layers": "how many dummy layers the particle builder lays (case/build.py)"}
