"""Bad input gets a clear error naming what is wrong."""

import numpy as np
import pytest
from pydantic import ValidationError

import riada
from riada import PhysicsParams, Simulation


def test_params_validation_names_the_field():
    with pytest.raises(ValidationError, match="dp"):
        PhysicsParams(dp=-0.01, cs_min=7.0)
    with pytest.raises(ValidationError, match="cs_min"):
        PhysicsParams(dp=0.02)
    with pytest.raises(ValidationError, match="alphaa"):
        PhysicsParams(dp=0.02, cs_min=7.0, alphaa=0.1)
    with pytest.raises(ValidationError, match="lj_p1"):
        PhysicsParams(dp=0.02, cs_min=7.0, lj_p1=2, lj_p2=4)


def test_fluid_outside_domain_is_an_error():
    p = PhysicsParams(dp=0.02, cs_min=7.0)
    fluid = np.array([[0.5, 0.5, 0.5], [2.0, 0.5, 0.5]])
    with pytest.raises(ValueError, match="outside the domain box"):
        Simulation(fluid, np.zeros((0, 3)), np.zeros((0, 3)), p, domain=([0, 0, 0], [1, 1, 1]))


def test_wall_outside_domain_is_an_error():
    p = PhysicsParams(dp=0.02, cs_min=7.0)
    with pytest.raises(ValueError, match="wall particle 0 .* outside the domain box"):
        Simulation(np.array([[0.5, 0.5, 0.5]]), np.array([[5.0, 0.5, 0.5]]), np.array([[1.0, 0, 0]]), p,
                   domain=([0, 0, 0], [1, 1, 1]))


def test_shape_and_dimension_errors():
    p = PhysicsParams(dp=0.02, cs_min=7.0)
    with pytest.raises(ValueError, match="fluid_pos"):
        Simulation(np.zeros((3, 4)), np.zeros((0, 3)), np.zeros((0, 3)), p)
    with pytest.raises(ValueError, match="gravity has 3 components but the run is 2D"):
        Simulation(np.array([[0.5, 0.5]]), np.zeros((0, 2)), np.zeros((0, 2)), p)
    with pytest.raises(ValueError, match="non-finite"):
        Simulation(np.array([[np.nan, 0.5, 0.5]]), np.zeros((0, 3)), np.zeros((0, 3)), p)


def test_cannot_change_fixed_params():
    sim = riada.setups.still_water(dp=0.05, dim=2)
    with pytest.raises(ValueError, match="dp"):
        sim.update_params(dp=0.01)
    sim.update_params(alpha=0.05)
    assert sim.params.alpha == 0.05
    with pytest.raises(ValidationError, match="alphaa"):
        sim.update_params(alphaa=0.05)
    with pytest.raises(ValidationError, match="alpha"):
        sim.update_params(alpha=-1.0)
    with pytest.raises(ValueError, match="lies before"):
        sim.advance(-1.0)
