"""Martin & Moyce (1952) n^2 = 2 surge front against the 2D simulation (SOURCE.md)."""

from pathlib import Path

import numpy as np
import pytest

from _common import load, plt, run_cached, save_figure, shared_data
from riada.post import front_position

pytestmark = pytest.mark.validation
HERE = Path(__file__).resolve().parent
A = 0.05715
G = 9.81


def simulated_front():
    case = load(HERE / "case.toml")
    r = run_cached(case, "martin_moyce_n2_2")
    dp = case.physics.dp
    t = np.array(r.times)
    x = np.array([front_position(r.snapshot(k)["position"], dp) for k in range(len(t))])
    # the column's face is at x = a; a particle stands for the cube around it
    return t * np.sqrt(2 * G / A), (x + 0.5 * dp) / A, r


def best_shift(T, Z, Tref, Zref, max_shift=0.3):
    shifts = np.linspace(-max_shift, max_shift, 121)
    err = [np.sqrt(np.mean(((np.interp(Tref + s, T, Z) - Zref) / Zref) ** 2)) for s in shifts]
    k = int(np.argmin(err))
    return shifts[k], err[k]


def test_front_against_table_2():
    T, Z, r = simulated_front()
    ref = shared_data("martin_moyce1952_front_n2_2.csv")
    sel = ref[(ref["T"] >= 0.84) & (ref["T"] <= 3.33)]
    shift, rms = best_shift(T, Z, sel["T"].to_numpy(), sel["Z"].to_numpy())
    unshifted = np.sqrt(np.mean(((np.interp(sel["T"], T, Z) - sel["Z"]) / sel["Z"]) ** 2))
    m = (T >= 1.43) & (T <= 3.33)
    slope = np.polyfit(T[m], Z[m], 1)[0]
    dT = 0.1
    Ti = np.arange(T[0], T[-1], dT)
    speed = np.diff(np.interp(Ti, T, Z)) / dT
    print(f"Martin & Moyce n2=2: RMS {unshifted:.3f} unshifted, {rms:.3f} after shift dT = {shift:+.3f}; "
          f"slope {slope:.3f} (table 1.32); max dZ/dT {speed.max():.2f} (Ritter 2)")
    p = plt()
    fig, ax = p.subplots(figsize=(6, 4))
    ax.plot(T, Z, "-", label="riada")
    ax.plot(T + shift, Z, "--", lw=0.8, label=f"riada, shifted by {shift:+.2f}")
    ax.plot(ref["T"], ref["Z"], "ko", ms=4, label="Martin & Moyce (1952) Table 2")
    ax.plot(T, 1 + 2 * T, ":", color="gray", label="Ritter dZ/dT = 2")
    ax.set(xlabel="T = t sqrt(2g/a)", ylabel="Z = x / a", xlim=(0, T[-1]), ylim=(1, Z.max() * 1.1),
           title="n^2 = 2 surge front")
    ax.legend()
    save_figure(fig, r, "front")
    assert rms < 0.10
    assert slope == pytest.approx(1.32, rel=0.15)
    assert speed.max() < 2.0
