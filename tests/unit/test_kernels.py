"""Kernel properties (SPEC §1 "Kernel"): normalisation and gradient consistency on a
lattice, compact support, dW/dr against finite differences, integral over space."""

import numpy as np
import pytest

from riada._core import testing as T

KERNELS = [(k, d) for k in ("wendland_c2", "cubic_spline") for d in (2, 3)]


def lattice(dim, dp, n=4, offset=0.0):
    ax = np.arange(-n, n + 1) * dp
    g = np.stack(np.meshgrid(*[ax] * dim, indexing="ij"), -1).reshape(-1, dim)
    return g + offset


@pytest.mark.parametrize("kind,dim", KERNELS)
def test_lattice_normalisation(kind, dim):
    dp, h = 0.02, 0.026
    g = lattice(dim, dp)
    w = T.kernel_w(kind, dim, np.linalg.norm(g, axis=1), h)
    assert abs((w * dp**dim).sum() - 1.0) < 0.015


@pytest.mark.parametrize("kind,dim", KERNELS)
def test_lattice_gradient_sum_zero_and_consistent(kind, dim):
    dp, h = 0.02, 0.026
    g = lattice(dim, dp)  # r_b - r_a for a at the origin
    r = np.linalg.norm(g, axis=1)
    f = T.kernel_f(kind, dim, r, h)
    grad = (-g) * f[:, None]  # grad_a W_ab = r_ab f, r_ab = r_a - r_b = -g
    s = grad.sum(axis=0) * dp**dim
    assert np.all(np.abs(s) < 1e-6 * np.abs(grad).sum(axis=0).max() * dp**dim + 1e-9)
    # first-order consistency: sum_b V_b (r_b - r_a) (x) grad_a W_ab = I
    m = (g[:, :, None] * grad[:, None, :]).sum(axis=0) * dp**dim
    assert np.allclose(m, np.eye(dim), atol=0.03)


@pytest.mark.parametrize("kind,dim", KERNELS)
def test_compact_support(kind, dim):
    h = 0.026
    r_out = np.linspace(2 * h * (1 + 1e-6), 5 * h, 50)
    assert np.all(T.kernel_w(kind, dim, r_out, h) == 0)
    assert np.all(T.kernel_f(kind, dim, r_out, h) == 0)
    r_in = np.linspace(0, 2 * h, 50, endpoint=False)
    assert np.all(T.kernel_w(kind, dim, r_in, h) > 0)
    assert np.all(T.kernel_f(kind, dim, r_in[1:], h) < 0)


@pytest.mark.parametrize("kind,dim", KERNELS)
def test_dwdr_matches_finite_differences(kind, dim):
    h = 1.0  # unit h keeps float32 differences well conditioned
    r = np.linspace(0.05, 1.95, 60)
    e = 1e-3
    fd = (T.kernel_w(kind, dim, r + e, h) - T.kernel_w(kind, dim, r - e, h)) / (2 * e)
    analytic = T.kernel_f(kind, dim, r, h) * r
    assert np.allclose(analytic, fd, rtol=5e-3, atol=2e-3 * np.abs(fd).max())


@pytest.mark.parametrize("kind,dim", KERNELS)
def test_integral_is_one(kind, dim):
    h = 0.5
    r = np.linspace(0, 2 * h, 20001)
    w = T.kernel_w(kind, dim, r, h)
    shell = 2 * np.pi * r if dim == 2 else 4 * np.pi * r**2
    assert abs(np.trapezoid(w * shell, r) - 1.0) < 1e-4
