"""Packings (`discs: - packing: {...}`), disc files (`- file: discs.csv`) and series frames
(`- series: {path, frame}`): ddaframe/packing.py through the scene builder.

Statistical tests: every seed is fixed, so each test is deterministic (it cannot be flaky);
the significance level ALPHA = 1e-3 says how unlikely a pass would be if the generator were
right and the seed unlucky, and each test also shows that a deliberately wrong distribution
fails at that level (so the test would catch a wrong generator).
"""
from __future__ import annotations

import copy
import math

import numpy as np
import pytest
from scipy import stats

from conftest import SMALL_SCENE_YAML, loaded, modules_after, write_scene
from ddaframe import Model, SceneError
from ddaframe.packing import random_packing, reachable_solid_fraction, write_disc_file
from ddaframe.runner import run_to_directory
from ddaframe.scene import schema
from ddaframe.scene.build import build_scene, build_scene_from_file

ALPHA = 1e-3
#: a non-convex (L-shaped) polygon, area 0.75
L_SHAPE = [[0.0, 0.0], [1.0, 0.0], [1.0, 0.5], [0.5, 0.5], [0.5, 1.0], [0.0, 1.0]]
MATERIALS = {"grain": {"density": 2.6, "young": 1.0e5, "poisson": 0.25},
             "rock": {"density": 2.0, "young": 1.0e4, "poisson": 0.3}}


def scene(*entries, **extra) -> dict:
    return {"time": {"dt": 1.0e-3, "steps": 2}, "materials": copy.deepcopy(MATERIALS),
            "discs": list(entries), **extra}


def packing(**keys) -> dict:
    """A packing entry: uniform radii 0.01-0.02 in the unit box, 200 discs, unless changed."""
    spec = {"radius": {"uniform": {"min": 0.01, "max": 0.02}}, "region": {"box": [0.0, 0.0, 1.0, 1.0]},
            "count": 200, "material": "grain"}
    spec.update(keys)
    if "solid_fraction" in keys and "count" not in keys:
        spec.pop("count")
    return {"packing": spec}


def generate(**keys):
    """The Packing of ``packing(**keys)`` (centres, radii, region)."""
    return random_packing(schema.Packing.model_validate(packing(**keys)["packing"]))


# ====================================================================== sizes


def test_uniform_radii_follow_the_requested_distribution():
    p = generate(count=3000, region={"box": [0.0, 0.0, 4.0, 4.0]}, seed=3)
    assert p.radius.shape == (3000,)
    right = stats.kstest(p.radius, stats.uniform(loc=0.01, scale=0.01).cdf)
    assert right.pvalue > ALPHA, right
    # a generator drawing from [0.01, 0.021] instead would be caught at this level
    wrong = stats.kstest(p.radius, stats.uniform(loc=0.01, scale=0.011).cdf)
    assert wrong.pvalue < ALPHA, wrong


def test_uniform_radii_are_not_biased_by_the_solid_fraction_target():
    # with a target fraction the radii are drawn until the area is reached: the same law
    p = generate(solid_fraction=0.3, region={"box": [0.0, 0.0, 3.0, 3.0]}, seed=5)
    assert p.radius.shape[0] > 3000
    assert stats.kstest(p.radius, stats.uniform(loc=0.01, scale=0.01).cdf).pvalue > ALPHA


@pytest.mark.parametrize("cuts", [(0.006, 0.03), (None, 0.03), (0.006, None)])
def test_truncated_lognormal_radii_follow_the_requested_distribution(cuts):
    median, sigma = 0.012, 0.4
    lo, hi = cuts
    ln = {"median": median, "sigma": sigma} | ({"min": lo} if lo else {}) | ({"max": hi} if hi else {})
    p = generate(radius={"lognormal": ln}, count=3000, region={"box": [0.0, 0.0, 4.0, 4.0]}, seed=11)
    a = (math.log(lo) - math.log(median)) / sigma if lo else -np.inf
    b = (math.log(hi) - math.log(median)) / sigma if hi else np.inf
    law = stats.truncnorm(a, b, loc=math.log(median), scale=sigma)        # of ln(radius)
    assert lo is None or p.radius.min() >= lo
    assert hi is None or p.radius.max() <= hi
    assert stats.kstest(np.log(p.radius), law.cdf).pvalue > ALPHA
    # the untruncated lognormal, or a sigma 25 % off, would be caught at this level
    if lo and hi:
        assert stats.kstest(np.log(p.radius), stats.norm(math.log(median), sigma).cdf).pvalue < ALPHA
    off = stats.truncnorm(a / 1.25, b / 1.25, loc=math.log(median), scale=1.25 * sigma)
    assert stats.kstest(np.log(p.radius), off.cdf).pvalue < ALPHA


def _chi_square(observed: np.ndarray, expected: np.ndarray) -> float:
    return float(stats.chisquare(observed, expected * observed.sum() / expected.sum()).pvalue)


def test_table_by_number_apportions_the_counts():
    radii, fractions = [0.01, 0.015, 0.02], [0.5, 0.3, 0.2]
    p = generate(radius={"table": {"radii": radii, "fractions": fractions}}, count=1001,
                 region={"box": [0.0, 0.0, 2.0, 2.0]})
    counts = np.array([np.count_nonzero(p.radius == r) for r in radii])
    assert counts.sum() == 1001
    # the counts are apportioned (largest remainder), so each is within one of n f
    assert np.all(np.abs(counts - 1001 * np.array(fractions)) < 1)
    assert _chi_square(counts, np.array(fractions)) > ALPHA
    # reading the fractions as area fractions instead would be caught at this level
    wrong = np.array(fractions) / np.array(radii) ** 2
    assert _chi_square(counts, wrong) < ALPHA


def test_table_by_area_gives_the_area_fractions():
    radii, fractions = [0.01, 0.02], [0.5, 0.5]
    box = {"box": [0.0, 0.0, 2.0, 2.0]}
    p = generate(radius={"table": {"radii": radii, "fractions": fractions, "by": "area"}},
                 solid_fraction=0.4, region=box)
    counts = np.array([np.count_nonzero(p.radius == r) for r in radii])
    area = counts * np.pi * np.array(radii) ** 2
    # the area split is the table's within one disc of each size
    assert np.all(np.abs(area / area.sum() - fractions) <= np.pi * np.array(radii) ** 2 / area.sum())
    number = np.array(fractions) / np.array(radii) ** 2          # by area -> by number
    assert _chi_square(counts, number) > ALPHA
    assert _chi_square(counts, np.array(fractions)) < ALPHA     # read as by number: caught


# ============================================================ fraction, region


@pytest.mark.parametrize("radius", [{"uniform": {"min": 0.01, "max": 0.02}},
                                    {"lognormal": {"median": 0.01, "sigma": 0.3, "min": 0.005, "max": 0.03}},
                                    {"table": {"radii": [0.01, 0.02], "fractions": [0.4, 0.6], "by": "area"}},
                                    {"table": {"radii": [0.01, 0.02], "fractions": [0.4, 0.6]}}])
@pytest.mark.parametrize("region", [{"box": [-1.0, 2.0, 0.5, 3.0]}, {"polygon": L_SHAPE}])
@pytest.mark.parametrize("target", [0.2, 0.45])
def test_the_solid_fraction_is_reached_within_half_a_disc(radius, region, target):
    p = generate(radius=radius, region=region, solid_fraction=target)
    area = 1.5 if "box" in region else 0.75
    assert p.region.area == pytest.approx(area, rel=1e-15)
    reached = float(np.sum(np.pi * p.radius**2)) / area
    # discreteness: the count whose area is closest to the target; a disc more or less
    # would move the fraction by its own area over the region's
    assert abs(reached - target) <= 0.5 * np.pi * p.radius.max() ** 2 / area + 1e-12
    _assert_valid(p.center, p.radius, region, gap=0.0)


def _assert_valid(center, radius, region, gap):
    """Every disc inside the region and none closer than gap to another; the checks are
    written here independently of ddaframe/packing.py (matplotlib's point-in-polygon, an
    explicit segment distance). Round-off tolerance: 1e-12 of the region's size."""
    from matplotlib.path import Path as MplPath
    from scipy.spatial.distance import pdist, squareform
    tol = 1e-12
    if "box" in region:
        x0, y0, x1, y1 = region["box"]
        assert np.all(center[:, 0] - radius >= x0 - tol) and np.all(center[:, 0] + radius <= x1 + tol)
        assert np.all(center[:, 1] - radius >= y0 - tol) and np.all(center[:, 1] + radius <= y1 + tol)
    else:
        poly = np.array(region["polygon"], dtype=float)
        assert MplPath(poly).contains_points(center).all()
        a, b = poly, np.roll(poly, -1, axis=0)
        for k in range(len(poly)):
            ab = b[k] - a[k]
            t = np.clip(((center - a[k]) @ ab) / (ab @ ab), 0.0, 1.0)
            dist = np.hypot(*(center - a[k] - t[:, None] * ab).T)
            assert np.all(dist >= radius - tol), k
    d = squareform(pdist(center))
    np.fill_diagonal(d, np.inf)
    clearance = d - radius[:, None] - radius[None, :]
    assert clearance.min() >= gap - tol


def test_the_count_is_honoured_with_the_gap_and_the_discs_go_largest_first():
    p = generate(count=300, min_gap=0.005, region={"polygon": L_SHAPE}, seed=4)
    assert p.radius.shape == (300,) and np.all(np.diff(p.radius) <= 0)
    _assert_valid(p.center, p.radius, {"polygon": L_SHAPE}, gap=0.005)


def test_a_seed_gives_one_packing_and_another_seed_another():
    a, b, c = generate(seed=7), generate(seed=7), generate(seed=8)
    np.testing.assert_array_equal(a.center, b.center)
    np.testing.assert_array_equal(a.radius, b.radius)
    assert not np.array_equal(a.radius, c.radius) and not np.array_equal(a.center, c.center)


def test_a_packing_scene_builds_and_starts_without_overlap():
    data = scene(packing(group="sand", velocity=[0.5, -1.0]),
                 {"center": [5.0, 5.0], "radius": 0.1, "material": "rock"},
                 contact={"normal": {"stiffness": 1.0e4}}, health={"max_initial_overlap": 0.0})
    s = build_scene(data)
    assert s.discs.count == 201
    assert s.discs.group[:200].tolist() == ["sand"] * 200 and s.discs.group[200] == ""
    np.testing.assert_array_equal(s.discs.velocity[:200], [[0.5, -1.0]] * 200)
    assert s.materials.names[s.discs.material[0]] == "grain" and s.discs.material[200] == 1
    Model(s).step(1)               # the initial-overlap check (limit 0) passes; it runs


def test_a_scene_without_these_entries_does_not_import_the_packing_module():
    code = f"import yaml, ddaframe; ddaframe.Model.from_dict(yaml.safe_load({SMALL_SCENE_YAML!r})).step(1)"
    modules = modules_after(code)
    assert "ddaframe.model" in modules and not loaded(modules, "ddaframe.packing")


def test_the_reachable_fraction_in_the_docs_is_reproduced():
    # docs/packings.md, the table of reachable fractions: row {table: ...}, column box
    found = reachable_solid_fraction({"material": "m", "region": {"box": [0, 0, 1, 1]},
                                      "radius": {"table": {"radii": [0.01, 0.02], "fractions": [0.5, 0.5],
                                                           "by": "area"}}})
    assert found == pytest.approx(0.598, abs=0.0005)           # printed to 3 decimals


# ============================================================= disc files


def test_file_scene_file_round_trip_is_bitwise(tmp_path):
    first = tmp_path / "first.csv"
    data = scene(packing(velocity=[0.25, -0.1], group="sand", count=150, seed=2),
                 packing(radius={"lognormal": {"median": 0.01, "sigma": 0.3, "max": 0.02}},
                         region={"polygon": [[2, 0], [3, 0], [2.5, 1]]}, count=50, material="rock"))
    made = build_scene(data)
    write_disc_file(first, made)
    path = write_scene(tmp_path, scene({"file": "first.csv"}))
    again = build_scene_from_file(path)
    for name in ("center", "radius", "material", "group", "velocity", "angular_velocity", "strain",
                 "strain_rate"):
        np.testing.assert_array_equal(getattr(again.discs, name), getattr(made.discs, name), name)
    second = write_disc_file(tmp_path / "second.csv", again)
    assert second.read_bytes() == first.read_bytes()
    # through a Model at step 0 (its state) the file is the same too
    third = write_disc_file(tmp_path / "third.csv", Model(again))
    assert third.read_bytes() == first.read_bytes()


def test_a_hand_written_file_with_optional_columns(tmp_path):
    (tmp_path / "d.csv").write_text(
        "# two discs\n"
        "radius, x, y, material, angular_velocity, strain\n"
        "0.5, 0.0, 0.0, rock, 2.0, 0.001\n"
        "\n"
        "0.25, 1.0, 0.0, grain, -1.0, 0.0\n")
    s = build_scene_from_file(write_scene(tmp_path, scene({"file": "d.csv"})))
    np.testing.assert_array_equal(s.discs.center, [[0.0, 0.0], [1.0, 0.0]])
    np.testing.assert_array_equal(s.discs.radius, [0.5, 0.25])
    assert s.discs.material.tolist() == [1, 0] and s.discs.group.tolist() == ["", ""]
    np.testing.assert_array_equal(s.discs.angular_velocity, [2.0, -1.0])
    np.testing.assert_array_equal(s.discs.strain, [0.001, 0.0])
    np.testing.assert_array_equal(s.discs.velocity, 0.0)
    write_disc_file(tmp_path / "w.csv", s)
    assert (tmp_path / "w.csv").read_text().splitlines() == [
        "x,y,radius,material,group,vx,vy,angular_velocity,strain,strain_rate",
        "0.0,0.0,0.5,rock,,0.0,0.0,2.0,0.001,0.0", "1.0,0.0,0.25,grain,,0.0,0.0,-1.0,0.0,0.0"]


# ============================================================ series frames


def test_a_series_frame_starts_a_scene(tmp_path):
    run = tmp_path / "run"
    data = scene(packing(count=30, region={"box": [0.0, 0.0, 0.5, 0.5]}, group="sand", velocity=[0.0, -0.5]),
                 {"row": {"start": [0.0, -0.05], "count": 6, "radius": 0.05, "material": "rock",
                          "group": "floor"}},
                 {"center": [2.0, 2.0], "radius": 0.05, "material": "rock", "strain_rate": 0.3},
                 gravity=[0.0, -9.8], contact={"normal": {"stiffness": 1.0e4}},
                 fixed_springs=[{"group": "floor", "stiffness": 1.0e5}], output={"series_every": 5})
    data["time"]["steps"] = 12
    model = Model.from_dict(data, base_dir=tmp_path)
    run.mkdir()
    assert run_to_directory(model, run, scene_path=tmp_path / "scene.yaml", handle_signals=False).status == "finished"
    s = model.state
    assert s.strain_rate[-1] != 0.0                    # the free disc's strain mode rings
    # a disc file of the state mid-run carries its strain rates too (they were dropped)
    write_disc_file(tmp_path / "mid.csv", model)
    mid = build_scene_from_file(write_scene(tmp_path, scene({"file": "mid.csv"}))).discs
    np.testing.assert_array_equal(mid.strain_rate, s.strain_rate)
    for path in ("run", "run/series", "run/series.pvd"):
        frame = build_scene_from_file(write_scene(tmp_path, scene({"series": {"path": path}}))).discs
        np.testing.assert_array_equal(frame.center, s.position)
        np.testing.assert_array_equal(frame.radius, s.radius)
        np.testing.assert_array_equal(frame.velocity, s.velocity)
        np.testing.assert_array_equal(frame.angular_velocity, s.angular_velocity)
        np.testing.assert_array_equal(frame.strain, s.strain)
        np.testing.assert_array_equal(frame.strain_rate, s.strain_rate)   # (it was dropped: 0)
        np.testing.assert_array_equal(frame.material, s.material)
        assert frame.group.tolist() == s.group.tolist()
    # frames 0 (the start) and -2 (step 10); the materials are matched by name
    first = build_scene_from_file(write_scene(tmp_path, {
        **scene({"series": {"path": "run", "frame": 0}}),
        "materials": {"rock": MATERIALS["rock"], "grain": MATERIALS["grain"]}})).discs
    start = build_scene(data).discs
    np.testing.assert_array_equal(first.center, start.center)
    assert first.material.tolist() == (1 - start.material).tolist()
    step10 = build_scene_from_file(write_scene(tmp_path, scene({"series": {"path": "run", "frame": -2}})))
    assert step10.discs.count == 37 and not np.array_equal(step10.discs.center, s.position)
    # errors: a frame that is not there, a material the new scene lacks, no series
    for entry, fragment in (({"path": "run", "frame": 4}, "the series has 4 frames (steps 0, 5, 10, 12)"),
                            ({"path": "run", "frame": -5}, "allowed: an integer in [-4, 3]"),
                            ({"path": "nowhere"}, "no ParaView series there")):
        with pytest.raises(SceneError) as err:
            build_scene_from_file(write_scene(tmp_path, scene({"series": entry})))
        assert fragment in str(err.value) and "discs[0].series" in str(err.value), str(err.value)
    lacking = scene({"series": {"path": "run"}})
    del lacking["materials"]["grain"]
    with pytest.raises(SceneError, match=r"discs\[0\]\.series.*unknown material 'grain'"):
        build_scene_from_file(write_scene(tmp_path, lacking))
    # a damaged frame is a one-line error (meshio.read printed and ended the process on it)
    last = sorted((run / "series").glob("discs_*.vtu"))[-1]
    last.write_bytes(last.read_bytes()[: len(last.read_bytes()) // 2])
    with pytest.raises(SceneError, match=r"discs\[0\]\.series.*cannot read frame 3"):
        build_scene_from_file(write_scene(tmp_path, scene({"series": {"path": "run"}})))


# ==================================================================== errors


def _bad_files(tmp_path):
    (tmp_path / "unknown.csv").write_text("x,y,radius,material\n0,0,1,rock\n3,0,1,granite\n")
    (tmp_path / "column.csv").write_text("x,y,material\n0,0,rock\n")
    (tmp_path / "value.csv").write_text("x,y,radius,material\n0,0,1,rock\n3,0,-1,rock\n")
    (tmp_path / "short.csv").write_text("x,y,radius,material\n0,0,1\n")
    (tmp_path / "extra.csv").write_text("x,y,radius,material,colour\n0,0,1,rock,red\n")
    (tmp_path / "vx.csv").write_text("x,y,radius,material,vx\n0,0,1,rock,1\n")
    (tmp_path / "empty.csv").write_text("x,y,radius,material\n")


#: entry -> fragments of the one-line message (field, value, what is allowed)
BROKEN = {
    "csv-unknown-material": ({"file": "unknown.csv"},
                             ["discs[0].file", "unknown.csv line 3: unknown material 'granite'",
                              "allowed: one of 'grain', 'rock'"]),
    "csv-missing-column": ({"file": "column.csv"}, ["discs[0].file", "column.csv line 1: no column 'radius'"]),
    "csv-bad-value": ({"file": "value.csv"}, ["value.csv line 3: radius is '-1'", "a number > 0"]),
    "csv-short-row": ({"file": "short.csv"}, ["short.csv line 2: 3 values, the header has 4 columns"]),
    "csv-unknown-column": ({"file": "extra.csv"}, ["unknown column 'colour'"]),
    "csv-vx-alone": ({"file": "vx.csv"}, ["column 'vx' without 'vy'"]),
    "csv-no-rows": ({"file": "empty.csv"}, ["empty.csv: no disc after the header"]),
    "csv-missing-file": ({"file": "missing.csv"}, ["discs[0].file", "cannot read the disc file", "'missing.csv'"]),
    "count-and-fraction": (packing(solid_fraction=0.3, count=10),
                           ["discs[0].packing", "give exactly one of 'count' or 'solid_fraction'"]),
    "unreachable-fraction": (packing(solid_fraction=0.8),
                             ["discs[0].packing.solid_fraction", "reached 0.", "got 0.8",
                              "placement stalls", "ddaframe pack"]),
    "unreachable-count": (packing(count=1200), ["discs[0].packing.count", "of 1,200 discs", "got 1200"]),
    # more disc area than the region has: refused before placement (it ran 14 s for 200,000)
    "count-beyond-the-area": (packing(count=200000), ["discs[0].packing.count", "discs cover",
                                                      "times the region's area", "no placement fits them"]),
    "polygon-two-vertices": (packing(region={"polygon": [[0, 0], [1, 0]]}),
                             ["discs[0].packing.region.polygon", "wrong number of items (2)", "at least 3"]),
    "polygon-crossing": (packing(region={"polygon": [[0, 0], [1, 0], [0, 1], [1, 1]]}),
                         ["discs[0].packing.region.polygon", "not simple"]),
    "table-sum": (packing(radius={"table": {"radii": [0.01, 0.02], "fractions": [0.5, 0.6]}}),
                  ["discs[0].packing.radius.table.fractions", "sum to 1.1", "summing to 1"]),
    "table-negative": (packing(radius={"table": {"radii": [0.01, 0.02], "fractions": [1.5, -0.5]}}),
                       ["discs[0].packing.radius.table.fractions[1]", "must be >= 0", "got -0.5"]),
    "table-lengths": (packing(radius={"table": {"radii": [0.01, 0.02], "fractions": [1.0]}}),
                      ["1 fractions for 2 radii"]),
    "two-distributions": (packing(radius={"uniform": {"min": 0.01, "max": 0.02},
                                          "table": {"radii": [0.01], "fractions": [1.0]}}),
                          ["discs[0].packing.radius", "give exactly one distribution"]),
    "radius-too-large": (packing(radius={"uniform": {"min": 0.4, "max": 0.6}}),
                         ["discs[0].packing.radius", "a radius of 0.", "does not fit"]),
    "empty-box": (packing(region={"box": [0, 0, 0, 1]}), ["discs[0].packing.region.box", "the box is empty"]),
    "unknown-material": (packing(material="sand"), ["discs[0].packing.material", "unknown material", "got 'sand'"]),
    "lognormal-empty-range": (packing(radius={"lognormal": {"median": 0.01, "sigma": 0.1, "min": 0.5, "max": 0.6}}),
                              ["discs[0].packing.radius.lognormal", "holds a probability of 0"]),
}


@pytest.mark.parametrize("case", list(BROKEN))
def test_broken_entries_are_one_line_errors(tmp_path, case):
    entry, fragments = BROKEN[case]
    _bad_files(tmp_path)
    path = write_scene(tmp_path, scene(entry))
    with pytest.raises(SceneError) as err:
        build_scene_from_file(path)
    message = str(err.value)
    assert "\n" not in message and message.startswith("scene.yaml: discs[0]"), message
    for fragment in fragments:
        assert fragment in message, (fragment, message)
