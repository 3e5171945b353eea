"""riada.post on synthetic data: the wave-front definition and the impact counter
(hysteresis, chatter, sub-threshold pulses, merging of close rises)."""

import numpy as np
import pandas as pd
import pytest

from riada.post import count_impacts, front_position, impact_times, wall_impacts


def pulses(t, centres, height=10.0, width=0.05):
    return sum(height * np.exp(-0.5 * ((t - c) / width) ** 2) for c in centres)


def test_counts_separate_pulses():
    t = np.linspace(0, 10, 5001)
    s = pulses(t, [1, 2.5, 4, 6, 8.5])
    assert count_impacts(t, s, high=5.0) == 5
    assert impact_times(t, s, high=5.0) == pytest.approx([1, 2.5, 4, 6, 8.5], abs=0.1)


def test_chatter_around_the_threshold_counts_once():
    t = np.linspace(0, 2, 4001)
    rng = np.random.default_rng(0)
    s = pulses(t, [1.0], width=0.2) + rng.normal(0, 0.5, t.size)  # noisy: crosses high many times on each flank
    plain = int(np.sum((s[1:] > 5.0) & (s[:-1] <= 5.0)))
    assert plain > 3  # a bare threshold would count several impacts
    assert count_impacts(t, s, high=5.0, low=1.0) == 1


def test_a_pulse_below_high_does_not_count():
    t = np.linspace(0, 3, 3001)
    s = pulses(t, [1.0]) + pulses(t, [2.0], height=4.0)
    assert count_impacts(t, s, high=5.0) == 1


def test_min_gap_merges_a_quick_second_rise():
    t = np.linspace(0, 3, 30001)
    s = pulses(t, [1.0, 1.25], width=0.03)
    assert count_impacts(t, s, high=5.0) == 2
    assert count_impacts(t, s, high=5.0, min_gap=0.5) == 1


def test_bad_arguments():
    t = np.linspace(0, 1, 11)
    with pytest.raises(ValueError, match="low"):
        count_impacts(t, t, high=1.0, low=2.0)
    with pytest.raises(ValueError, match="non-decreasing"):
        count_impacts(t[::-1], t, high=1.0)
    with pytest.raises(ValueError, match="one length"):
        count_impacts(t, t[:-1], high=1.0)


def test_front_skips_spray_and_ignores_particles_off_the_floor():
    dp = 0.01
    x, z = np.meshgrid(np.arange(0, 0.8, dp), np.arange(0, 0.05, dp), indexing="ij")
    body = np.stack([x.ravel(), z.ravel()], axis=1)           # surge tip at x = 0.79
    spray = np.array([[1.2, 0.01], [1.1, 0.02]])              # two droplets ahead, on the floor
    jet = np.array([[1.5, 0.4]])                              # high up: not on the floor band
    pos = np.concatenate([body, spray, jet])
    assert front_position(pos, dp) == pytest.approx(0.79)
    assert front_position(pos, dp, skip=0) == pytest.approx(1.2)
    pos3 = np.insert(pos, 1, 0.05, axis=1)                    # the same in 3D (x, y, z)
    assert front_position(pos3, dp) == pytest.approx(0.79)
    assert np.isnan(front_position(pos[pos[:, -1] > 0.3], dp))


def _sloshing_series(n_hits, period=1.5, F_rest=10.0, amp=4.0, noise=3.0, seed=0):
    """End-wall loads of a synthetic sloshing tank: the column's own thrust on the
    upstream wall decaying at the start, then alternating run-ups on the two walls."""
    import pandas as pd

    rng = np.random.default_rng(seed)
    t = np.arange(0, 10.0, 0.01)
    lo = np.where(t < 0.6, 60 * (1 - t / 0.6) * (1 + 0.8 * np.sin(60 * t)), F_rest)
    hi = np.full_like(t, F_rest)
    hi[t < 0.4] = 0.0
    for k in range(n_hits):
        t0 = 0.5 + k * period
        pulse = amp * F_rest * np.exp(-((t - t0 - 0.15) / 0.1) ** 2)
        (hi if k % 2 == 0 else lo)[:] += pulse
    lo += rng.normal(0, noise, t.shape)
    hi += rng.normal(0, noise, t.shape)
    return pd.DataFrame({"t": t, "F_xlo": lo, "F_xhi": hi})


@pytest.mark.parametrize("n_hits", [1, 4, 6])
def test_wall_impacts_counts_run_ups_not_the_column_or_noise(n_hits):
    from riada.post import wall_impacts

    ts = _sloshing_series(n_hits)
    im = wall_impacts(ts, F_rest=10.0)
    assert im.count == n_hits
    assert im.times_hi[0] == pytest.approx(0.5 + 0.15, abs=0.15)
    assert all(t > im.times_hi[0] for t in im.times_lo)  # the decaying column is not an impact


def test_wall_impacts_weak_run_ups_do_not_count():
    from riada.post import wall_impacts

    ts = _sloshing_series(5, amp=0.5, noise=1.0)  # run-ups to 1.5 F_rest < 2 F_rest
    assert wall_impacts(ts, F_rest=10.0).count == 0


def test_rest_load_and_energy_budget():
    import pandas as pd

    from riada.post import energy_budget, rest_load

    # 0.0252 m^3 in the 1.6 x 0.15 m tank: d = 0.105 m
    assert rest_load(0.0252, 1.6, 0.15) == pytest.approx(0.5 * 1000 * 9.81 * 0.105**2 * 0.15)
    t = np.linspace(0, 10, 1001)
    b = energy_budget(pd.DataFrame({"t": t, "e_total": 30 - t, "e_injected": 0.5 * t}))
    assert b.E_integral == pytest.approx(250.0) and b.dE_integral == pytest.approx(25.0)
    assert b.E0 == 30 and b.dE_end == pytest.approx(5.0)


def test_wall_impacts_alternate_drops_a_second_rise_on_the_same_wall():
    from riada.post import wall_impacts

    ts = _sloshing_series(4)  # hits: hi 0.65, lo 2.15, hi 3.65, lo 5.15
    t = ts["t"].to_numpy()
    ts.loc[(t > 2.9) & (t < 3.1), "F_xlo"] += 60.0  # a splash on the upstream wall, 0.75 s after its hit
    assert wall_impacts(ts, F_rest=10.0).count == 5
    assert wall_impacts(ts, F_rest=10.0, alternate=True).count == 4


def test_wall_impacts_a_burst_on_both_walls_at_once_is_not_a_front():
    from riada.post import wall_impacts

    ts = _sloshing_series(4)  # hits: hi 0.65, lo 2.15, hi 3.65, lo 5.15
    t = ts["t"].to_numpy()
    burst = 50.0 * np.exp(-((t - 7.0) / 0.05) ** 2)  # the whole tank rings: both walls loaded at t = 7 s
    ts["F_xlo"] += burst
    ts["F_xhi"] += np.roll(burst, 3)                   # 0.03 s later on the other wall
    im = wall_impacts(ts, F_rest=10.0)
    assert im.count == 4
    assert len(im.bursts) == 2 and all(abs(b - 7.0) < 0.1 for b in im.bursts)
    assert wall_impacts(ts, F_rest=10.0, burst_window=0.0).count == 6  # rule 4 off: two more
    with pytest.raises(ValueError, match="burst_window"):
        wall_impacts(ts, F_rest=10.0, burst_window=-1.0)


def test_a_reservoir_at_the_far_end_mirrors_front_and_impacts():
    """The same dam break mirrored in x (the water against the x-high wall, the front
    running toward -x): flow_direction says -1, the front is the lowest x, and the
    impacts are counted as on the original, the resting load at t = 0 not among them."""
    from riada.post.dam_break import flow_direction

    tank = {"kind": "tank", "lo": [0.0, 0.0], "hi": [1.6, 0.6]}
    assert flow_direction({"walls": [tank], "fluid": [{"kind": "box", "lo": [0.0, 0.0], "hi": [0.6, 0.3]}]}) == 1
    assert flow_direction({"walls": [tank], "fluid": [{"kind": "box", "lo": [1.0, 0.0], "hi": [1.6, 0.3]}]}) == -1
    pos = np.array([[1.0 - 0.01 * k, 0.01] for k in range(20)])
    assert front_position(pos, 0.01, skip=2, direction=-1) == pytest.approx(0.83)
    assert front_position(pos * [-1, 1] + [1.6, 0], 0.01, skip=2) == pytest.approx(1.6 - 0.83)
    # loads: the column rests on the upstream wall (3 F_rest at t = 0, falling), the front hits the
    # downstream wall at 0.5 s and comes back to the upstream one at 1.5 s
    t = np.arange(0.0, 3.0, 0.005)
    up = 3.0 * np.exp(-t / 0.1) + 4.0 * np.exp(-((t - 1.5) / 0.08) ** 2)
    down = 4.0 * np.exp(-((t - 0.5) / 0.08) ** 2)
    lobovsky = pd.DataFrame({"t": t, "F_xlo": up, "F_xhi": down})
    mirrored = pd.DataFrame({"t": t, "F_xlo": down, "F_xhi": up})
    a = wall_impacts(lobovsky, 1.0)
    b = wall_impacts(mirrored, 1.0, upstream="hi")
    assert a.count == b.count == 2
    assert a.times_hi == b.times_lo and a.times_lo == b.times_hi and min(a.times) > 0.3
    # counted as if the water started at x low, the resting column is an "impact" at t = 0
    assert min(wall_impacts(mirrored, 1.0).times) < 0.1
