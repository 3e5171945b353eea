"""The wall-model table (issue 22): every validation check with each wall model and
density filter, at dp 0.02 and 0.01 m, and the uncorrected impact counts at dp 0.02.
Each check runs as `pytest -m validation` under RIADA_VALIDATION_SET (runs cached in
validation/_runs/ as usual); the script collects what each check prints and whether it
passed, into validation/_runs/wall_models.csv, and prints the Markdown table.

    python validation/wall_models.py                  # all combinations (about 30 min on 2 cores)
    python validation/wall_models.py --only mdbc_fourtakas --impacts
"""

from __future__ import annotations

import argparse
import csv
import os
import re
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
COMBOS = {  # name -> physics overrides
    "lj_clip": ["physics.boundary=lennard_jones", "physics.density_filter=sigma_clip"],
    "lj_fourtakas": ["physics.boundary=lennard_jones", "physics.density_filter=delta_sph_fourtakas2019"],
    "dummy_fourtakas": ["physics.boundary=dummy_adami2012", "physics.density_filter=delta_sph_fourtakas2019"],
    "mdbc_fourtakas": ["physics.boundary=mdbc_english2022", "physics.density_filter=delta_sph_fourtakas2019"],
}
# the riada preset's walls and filter with less XSPH (sessions 20-21): XSPH shrinks the fluid's
# volume (docs/theory/clumping.md); the table in validation/README.md, "XSPH in the wall-model table"
COMBOS |= {f"dummy_fourtakas_xsph{tag}": [*COMBOS["dummy_fourtakas"], f"physics.xsph_eps={eps}"]
           for tag, eps in (("0", 0.0), ("025", 0.25))}
# ... and with continuity moved by the XSPH velocity (session 22), which keeps the volume
COMBOS |= {"dummy_fourtakas_xcont": [*COMBOS["dummy_fourtakas"], "physics.xsph_continuity=true"]}
# ... and with particle shifting too (Lind et al. 2012, A = 2; docs/theory/shifting.md)
COMBOS |= {"dummy_fourtakas_xcont_shift": [*COMBOS["dummy_fourtakas_xcont"], "physics.shifting_A=2.0"]}
# ... and with the kernel-gradient correction (session 23; docs/theory/kernel_correction.md)
COMBOS |= {"dummy_fourtakas_xcont_kgc": [*COMBOS["dummy_fourtakas_xcont"], "physics.kernel_correction=true"]}
CHECKS = [  # (label, folder, extra overrides, env)
    ("martin_moyce", "front_martin_moyce", [], {}),
    ("h300_dp0.02", "lobovsky_h300_first_impact", ["physics.dp=0.02"], {}),
    ("h300_dp0.01", "lobovsky_h300_first_impact", [], {}),
    ("hydrostatic", "hydrostatic", [], {"RIADA_VALIDATION_DPS": "0.02 0.01"}),
]
KEEP = re.compile(r"(Martin & Moyce|Lobovsky H300|sensor 2|dp 0\.0\d*: RMS|observed orders|wall patches)")


def run_check(combo: str, label: str, folder: str, extra: list[str], env: dict, threads: int) -> dict:
    e = dict(os.environ, **env)
    e["RIADA_VALIDATION_SET"] = " ".join([*COMBOS[combo], *extra, f"run.threads={threads}"])
    p = subprocess.run([sys.executable, "-m", "pytest", "-m", "validation", str(HERE / folder), "-s", "-q", "-rA",
                        "-p", "no:cacheprovider"], capture_output=True, text=True, cwd=HERE.parent, env=e)
    # a printed line may follow pytest's progress marks (".", "F") on the same line
    lines = [l[KEEP.search(l).start():].strip() for l in p.stdout.splitlines() if KEEP.search(l)]
    outcome = {m.group(2): m.group(1) for m in re.finditer(r"^(PASSED|FAILED|ERROR) \S+::(\S+)", p.stdout, re.M)}
    return {"combo": combo, "check": label, "outcome": "; ".join(f"{k}: {v}" for k, v in outcome.items()),
            "printed": " | ".join(lines)}


def impacts(combo: str, H: int, threads: int) -> dict:
    """Uncorrected end-wall impacts in 10 s, Lobovsky H30/H60 at dp 0.02 (riada preset)."""
    import riada

    out = HERE / "_runs" / f"impacts_{combo}_H{H}_dp0.02"
    case = riada.load_case(HERE.parent / "cases" / f"lobovsky_h{H}_dp0.02.toml", COMBOS[combo])
    if not (out / "run.json").exists() or riada.read_run(out).info.get("status") != "finished":
        import shutil

        shutil.rmtree(out, ignore_errors=True)
        riada.Simulation.from_case(case, threads=threads).run(out)
    r = riada.read_run(out)
    im = riada.post.run_impacts(r)
    return {"combo": combo, "check": f"impacts_H{H}_dp0.02", "outcome": r.info["status"],
            "printed": f"{im.count} impacts at {[round(t, 2) for t in im.times]}; "
                       f"crossed {int(r.timeseries['n_crossed_ever'].max())}, "
                       f"behind {int(r.timeseries['n_behind_wall'].max())}, out {int(r.timeseries['n_out'].max())}, "
                       f"wall {r.info['wall_s']:.0f} s"}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", nargs="*", default=list(COMBOS))
    ap.add_argument("--checks", nargs="*", default=[c[0] for c in CHECKS])
    ap.add_argument("--impacts", action="store_true", help="also the 10 s uncorrected impact runs (H30, H60)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--table", type=Path, default=HERE / "_runs" / "wall_models.csv",
                    help="results CSV (one per driver when several run side by side)")
    a = ap.parse_args()
    table = a.table
    table.parent.mkdir(exist_ok=True)
    rows = list(csv.DictReader(table.open())) if table.exists() else []
    for combo in a.only:
        todo = [c for c in CHECKS if c[0] in a.checks]
        for label, folder, extra, env in todo:
            row = run_check(combo, label, folder, extra, env, a.threads)
            print(f"{combo:16s} {label:12s} {row['outcome']}\n    {row['printed']}", flush=True)
            rows = [r for r in rows if (r["combo"], r["check"]) != (combo, label)] + [row]
            _write(table, rows)
        if a.impacts:
            for H in (30, 60):
                row = impacts(combo, H, a.threads)
                print(f"{combo:16s} {row['check']:12s} {row['outcome']}\n    {row['printed']}", flush=True)
                rows = [r for r in rows if (r["combo"], r["check"]) != (combo, row["check"])] + [row]
                _write(table, rows)


def _write(path: Path, rows: list[dict]) -> None:
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, ["combo", "check", "outcome", "printed"])
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    main()
