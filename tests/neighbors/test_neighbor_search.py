"""Neighbour search (cell keys -> counting sort -> neighbour runs) against an O(N^2)
brute force: negative coordinates, particles on cell faces, empty and crowded cells,
particles outside the box (never paired)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from riada._core import testing as T


def brute(pos, radius, lo, hi):
    pos = pos.astype(np.float32)
    lo, hi = np.asarray(lo, np.float32), np.asarray(hi, np.float32)  # the engine's box, in its precision
    inside = np.all((pos >= lo) & (pos < hi), axis=1)
    d2 = ((pos[:, None, :] - pos[None, :, :]) ** 2).sum(-1)
    ok = np.triu(d2 < np.float32(radius) ** 2, 1) & inside[:, None] & inside[None, :]
    i, j = np.nonzero(ok)
    return set(zip(i.tolist(), j.tolist()))


def engine(pos, lo, hi, cell, radius):
    dim = pos.shape[1]
    f = T.neighbor_pairs_2d if dim == 2 else T.neighbor_pairs_3d
    pairs = f(np.ascontiguousarray(pos.T.astype(np.float32)), list(lo), list(hi), cell, radius)
    got = set(map(tuple, pairs.tolist()))
    assert len(got) == len(pairs), "a pair was reported twice"
    return got


@pytest.mark.parametrize("dim", [2, 3])
def test_random_cloud_with_negative_coordinates(dim):
    rng = np.random.default_rng(7)
    pos = rng.uniform(-1.0, 0.5, (1500, dim)).astype(np.float32)
    lo, hi = [-1.05] * dim, [0.6] * dim
    assert engine(pos, lo, hi, 0.12, 0.12) == brute(pos, 0.12, np.array(lo), np.array(hi))


@pytest.mark.parametrize("dim", [2, 3])
def test_particles_on_cell_faces(dim):
    cell = 0.25
    ax = np.arange(-4, 5) * cell  # every coordinate on a cell face, including the box faces
    pos = np.stack(np.meshgrid(*[ax] * dim, indexing="ij"), -1).reshape(-1, dim).astype(np.float32)
    lo, hi = [-1.0] * dim, [1.25] * dim
    want = brute(pos, cell * 1.0001, np.array(lo), np.array(hi))
    assert len(want) > 0
    assert engine(pos, lo, hi, cell, cell * 1.0001) == want


@pytest.mark.parametrize("dim", [2, 3])
def test_crowded_and_empty_cells(dim):
    rng = np.random.default_rng(3)
    crowd = rng.normal(0.0, 0.01, (400, dim))  # hundreds of particles in one cell
    sparse = rng.uniform(-2.0, 2.0, (40, dim))  # most cells empty
    pos = np.concatenate([crowd, sparse]).astype(np.float32)
    lo, hi = [-2.0] * dim, [2.0] * dim
    assert engine(pos, lo, hi, 0.1, 0.1) == brute(pos, 0.1, np.array(lo), np.array(hi))


def test_outside_particles_are_not_paired():
    pos = np.array([[0.5, 0.5, 0.5], [0.55, 0.5, 0.5], [1.02, 0.5, 0.5], [1.03, 0.5, 0.5], [np.nan, 0, 0]],
                   np.float32)
    got = engine(pos, [0, 0, 0], [1.0, 1.0, 1.0], 0.1, 0.1)
    assert got == {(0, 1)}


@settings(max_examples=40, deadline=None)
@given(
    dim=st.sampled_from([2, 3]),
    n=st.integers(1, 300),
    seed=st.integers(0, 2**31 - 1),
    scale=st.floats(0.05, 3.0),
    shift=st.floats(-5.0, 5.0),
    cell_over_r=st.floats(1.0, 2.5),
)
def test_property_matches_brute_force(dim, n, seed, scale, shift, cell_over_r):
    rng = np.random.default_rng(seed)
    pos = (rng.uniform(-1, 1, (n, dim)) * scale + shift).astype(np.float32)
    if n > 4:  # snap a few onto a coarse lattice so that exact ties happen
        pos[: n // 4] = np.round(pos[: n // 4] / (scale / 4)) * (scale / 4)
    radius = scale / 5
    lo = np.full(dim, shift - scale * 0.9)  # part of the cloud lies outside the box
    hi = np.full(dim, shift + scale * 1.1)
    assert engine(pos, lo, hi, radius * cell_over_r, radius) == brute(pos, radius, lo, hi)


@settings(max_examples=20, deadline=None)
@given(arrays(np.float32, st.tuples(st.integers(2, 60), st.just(3)), elements=st.floats(-1, 1, width=32)))
def test_property_arbitrary_points(pos):
    lo, hi = np.full(3, -1.0), np.full(3, 1.0)
    assert engine(pos, lo, hi, 0.3, 0.3) == brute(pos, 0.3, lo, hi)
