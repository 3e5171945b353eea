"""Bad input gets a CaseError naming the key, never a traceback, a crash or the
machine's memory (issue 21): non-finite and boolean numbers, absurd coordinates and
sizes, unsafe names, overrides of the wrong shape, deep nesting, overlapping fluid,
fluid on a wall, and an up-front size estimate (riada/case/estimate.py)."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import riada
from riada.case import CaseError, build_particles, load_case
from riada.case.estimate import estimate
from riada.case.fingerprint import run_fingerprint
from riada.run import resolved_case

CASES = Path(__file__).resolve().parents[2] / "cases"
D2 = CASES / "dam_break_2d.toml"
H30 = CASES / "lobovsky_h30_dp0.02.toml"


def refused(path, *overrides) -> str:
    with pytest.raises(CaseError) as e:
        build_particles(load_case(path, list(overrides)))
    return str(e.value)


@pytest.mark.parametrize("value", ["inf", "-inf", "nan"])
def test_non_finite_physics_values_are_refused(value):
    assert "physics.beta" in refused(D2, f"physics.beta={value}")
    assert "physics.correction.coef" in refused(D2, f"physics.correction.coef={value}")


@pytest.mark.parametrize("cs_min", ["2.2250738585e-313", "1e-160"])
def test_a_sound_speed_too_small_for_a_hydrostatic_start_names_cs_min(cs_min):
    # found by the fuzzer: a denormal cs_min makes B = rho0 cs_min^2 / gamma zero, and the
    # hydrostatic densities infinite (the engine then refused them naming no key)
    msg = refused(D2, f"physics.cs_min={cs_min}", "fluid.0.density=hydrostatic")
    assert "physics.cs_min" in msg and "fluid[0].density" in msg


def test_true_is_not_a_number_but_is_an_on_off_switch():
    assert "beta: expected a number, got true" in refused(D2, "physics.beta=true")
    assert "expected a number" in refused(D2, "fluid.0.lo=[0.0, true]")
    load_case(D2, ["walls.0.open_top=false", "output.walls=false"])  # real switches still take it


def test_absurd_coordinates_are_refused_with_the_key():
    assert "fluid[0].lo[0]" in refused(D2, "fluid.0.lo=[-1e300, 0.0]")
    assert "walls[0].hi[1]" in refused(D2, "walls.0.hi=[1.6, 1e9]")


@pytest.mark.parametrize("name", ["a/b", "../up", "..", ".", "a\\\\b", "with space"])
def test_a_case_name_cannot_leave_its_folder(name):
    msg = refused(D2, f'name="{name}"')
    assert "name:" in msg


def test_threads_beyond_the_machine_are_refused_before_the_engine_starts():
    assert "run.threads" in refused(D2, "run.threads=100000")
    case = load_case(D2, ["run.threads=1024"])
    with pytest.raises(CaseError, match="more than 4 per processor"):
        riada.Simulation.from_case(case)


@pytest.mark.parametrize("override, words", [
    ("fluid.kind=box", "fluid is a list (give an index, e.g. fluid.0.kind)"),
    ("physics.dp.x=1", "physics.dp is not a table"),
    ("fluid.\u00b2=1", "fluid is a list"),
    ("fluid.7.lo=[0, 0]", "fluid.7: does not exist"),
    ("=1", "is not a key"),
    ("physics..dp=1", "is not a key"),
    ("physics", "expected key=value"),
])
def test_overrides_of_the_wrong_shape_are_case_errors(override, words):
    with pytest.raises(CaseError) as e:
        load_case(D2, [override])
    assert words in str(e.value)


@pytest.mark.parametrize("override", ["physics=3", "physics.alpha_vor=3", "physics.dp=[0.1, 0.2]",
                                      "fluid=1", "walls.0=[1, 2]", "run.t_end={a = 1}"])
def test_a_value_of_the_wrong_shape_names_its_key(override):
    key = override.split("=")[0].replace(".0", "[0]")
    assert key in refused(D2, override)


def test_deep_nesting_is_refused(tmp_path):
    deep = tmp_path / "deep.toml"
    deep.write_text(D2.read_text() + "\nextra = " + "[" * 5000 + "]" * 5000 + "\n")
    with pytest.raises(CaseError, match="nested"):
        load_case(deep)
    deep.write_text(D2.read_text() + "\nextra = " + "[" * 30 + "]" * 30 + "\n")
    with pytest.raises(CaseError, match="nested more than 16 deep"):
        load_case(deep)


def test_a_huge_bad_value_is_quoted_short():
    msg = refused(D2, "physics.dp=" + '"' + "x" * 5000 + '"')
    assert "physics.dp" in msg and len(msg) < 600 and "characters)" in msg


def test_a_case_too_big_for_max_particles_is_refused_before_building():
    msg = refused(H30, "physics.dp=0.0005")
    assert "run.max_particles" in msg and "physics.dp" in msg and "fluid" in msg
    msg = refused(D2, "run.max_particles=1000")
    assert "more than run.max_particles = 1e+03" in msg


def test_a_case_too_big_for_the_memory_is_refused_under_an_address_space_limit():
    """The estimate is compared with the memory this process may still take: under a
    4 GiB RLIMIT_AS, a 3D case of ~3e7 particles (about 10 GiB) is refused at once, not after
    minutes of building."""
    code = ("import resource, riada\n"
            "resource.setrlimit(resource.RLIMIT_AS, (4 * 2**30, 4 * 2**30))\n"
            "from riada.case import CaseError, build_particles, load_case\n"
            f"c = load_case({str(H30)!r}, ['physics.dp=0.001'])\n"
            "try:\n    build_particles(c)\nexcept CaseError as e:\n    print('refused:', e)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
    assert "refused:" in r.stdout and "available here" in r.stdout and "physics.dp" in r.stdout


@pytest.mark.parametrize("case", ["dam_break_2d.toml", "dam_break_obstacle_3d.toml", "lobovsky_h30_dp0.02.toml"])
def test_the_estimate_bounds_the_built_counts(case):
    c = load_case(CASES / case, ["physics.boundary=dummy_adami2012", "physics.density_filter=delta_sph_molteni2009"])
    est, p = estimate(c), build_particles(c)
    assert all(e >= n for e, n in zip(est.fluid, p.fluid_counts))
    assert all(e >= n for e, n in zip(est.walls, p.wall_counts))
    assert est.dummies >= 0.95 * len(p.dummy_pos)  # shared edges are kept once
    assert sum(est.fluid) < 1.6 * len(p.fluid_pos) and sum(est.walls) < 1.6 * len(p.wall_pos)


def _two_blocks(tmp_path, second_lo, second_hi, extra=""):
    text = D2.read_text().split("[[fluid]]")[0] + f"""
[[fluid]]
kind = "box"
lo = [0.0, 0.0]
hi = [0.4, 0.3]

[[fluid]]
kind = "box"
lo = {second_lo}
hi = {second_hi}
{extra}
[run]
t_end = 0.1
"""
    p = tmp_path / "two.toml"
    p.write_text(text)
    return p


def test_overlapping_fluid_blocks_are_refused_and_disjoint_ones_accepted(tmp_path):
    msg = refused(_two_blocks(tmp_path, "[0.2, 0.0]", "[0.6, 0.3]"))
    assert "fluid[0] and fluid[1] overlap" in msg
    p = build_particles(load_case(_two_blocks(tmp_path, "[0.6, 0.0]", "[0.9, 0.3]")))
    nodes = np.round(p.fluid_pos / 0.01).astype(np.int64)
    assert len(np.unique(nodes, axis=0)) == len(nodes)


def test_fluid_on_a_wall_is_refused(tmp_path):
    """A partition (a second tank inside the first) that the fluid block covers: the
    fluid is inside a tank, clear of that tank's walls, but sits on the partition's."""
    base = D2.read_text()
    assert "[[walls]]" in base
    text = base.replace("[[fluid]]", '[[walls]]\nkind = "tank"\nlo = [0.8, 0.0]\nhi = [1.0, 0.2]\n\n[[fluid]]', 1)
    text = text.replace("hi = [0.60, 0.30]", "hi = [1.2, 0.30]")
    p = tmp_path / "partition.toml"
    p.write_text(text)
    c = load_case(p)
    if not any(f.hi[0] > 0.8 for f in c.fluid):
        pytest.skip("the 2D dam break's fluid block was not where this test expects it")
    msg = refused(p)
    assert "lies on walls[1]" in msg and "fluid[0]" in msg


def test_the_guards_are_not_part_of_the_fingerprint():
    a = resolved_case(load_case(D2))
    b = resolved_case(load_case(D2, ["run.max_particles=1e6"]))
    assert run_fingerprint(a) == run_fingerprint(b)


def test_a_list_where_the_preset_name_goes_names_the_key(tmp_path):
    with pytest.raises(riada.CaseError, match=r"preset: Input should be 'riada' or 'paper'"):
        riada.load_case(CASES / "lobovsky_h30_dp0.02.toml", ['preset=["paper"]'])


def test_an_stl_wall_spacing_far_below_its_triangles_is_refused_before_subdividing(tmp_path):
    """One 1 m x 1 cm strip subdivided to 0.1 mm: 14 halvings, 4^14 triangles of each of
    its two, far more than the area / spacing^2 of a well-shaped mesh would say."""
    trimesh = pytest.importorskip("trimesh")

    strip = trimesh.Trimesh([[0.1, 0.02, 0.05], [0.9, 0.02, 0.05], [0.9, 0.03, 0.05], [0.1, 0.03, 0.05]],
                            [[0, 1, 2], [0, 2, 3]])
    strip.export(tmp_path / "strip.stl")
    (tmp_path / "c.toml").write_text("""schema_version = 1
dim = 3
[physics]
dp = 0.02
cs_min = 7.0
[run]
t_end = 0.1
[[walls]]
kind = "tank"
lo = [0.0, 0.0, 0.0]
hi = [1.0, 0.1, 0.3]
[[walls]]
kind = "stl"
file = "strip.stl"
spacing = 0.0001
[[fluid]]
kind = "box"
lo = [0.0, 0.0, 0.0]
hi = [0.2, 0.1, 0.1]
""")
    case = riada.load_case(tmp_path / "c.toml")
    with pytest.raises(riada.CaseError, match=r"more than run.max_particles .* walls\[1\].spacing = 0.0001 m; its triangles"):
        build_particles(case)


def test_check_of_a_case_of_millions_answers_from_the_estimate():
    r = subprocess.run([sys.executable, "-m", "riada.cli", "check", str(CASES / "lobovsky_h30_dp0.02.toml"),
                        "--set", "physics.dp=0.002"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "counts are estimates" in r.stdout and "riada check --build" in r.stdout
