"""Case files: schema (TOML, versioned), loading with clear errors, presets, and the
building of particles from a case. See docs/user/cases.md."""

from .build import Particles, build_particles
from .load import CaseError, apply_overrides, load_case, read_toml, validate_case
from .presets import PRESETS
from .schema import SCHEMA_VERSION, Case

__all__ = ["Case", "CaseError", "PRESETS", "Particles", "SCHEMA_VERSION", "apply_overrides", "build_particles",
           "load_case", "read_toml", "validate_case"]
