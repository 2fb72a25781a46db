"""The ParaView series read back with meshio: names, shapes and values against the model.

VTU stores float64 in binary, so the values read back equal the model's arrays exactly;
the comparisons are bitwise (``assert_array_equal``) except the disc stress, which is
the model's E eps / (1 - nu) computed once more here (same expression, same rounding).
"""
from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

from ddaframe import Model
from ddaframe.runner import run_to_directory
from ddaframe.series import STATE_CODES, read_pvd

DISC_FIELDS = {"id": (), "radius": (), "current_radius": (), "velocity": (3,),
               "angular_velocity": (), "rotation": (), "strain": (), "strain_rate": (), "stress": (),
               "material": (), "group": ()}
CONTACT_FIELDS = ("normal_force", "shear_force", "state", "penetration", "disc_i", "disc_j")


def scene(steps=60, every=20) -> dict:
    """Three discs in a row hit from the left by a spinning disc (its contact slips),
    under gravity, with friction; the last two start barely overlapping (their contact
    sticks, then opens); a fixed spring on the last disc and a point load on the first."""
    return {
        "time": {"dt": 1e-4, "steps": steps},
        "gravity": [0.0, -9.8],
        "materials": {"rock": {"density": 2.6, "young": 1e5, "poisson": 0.25},
                      "soft": {"density": 2.0, "young": 1e4, "poisson": 0.3}},
        "discs": [{"center": [0.0, 0.02], "radius": 0.5, "material": "rock", "velocity": [2.0, 0.0],
                   "angular_velocity": 3.0, "group": "striker"},
                  {"center": [1.0, 0.0], "radius": 0.5, "material": "soft"},
                  {"center": [1.999, -0.01], "radius": 0.5, "material": "soft", "group": "end"}],
        "contact": {"normal": {"stiffness": 1e5}, "shear": {"stiffness": 5e4, "friction": 0.2}},
        "fixed_springs": [{"disc": 2, "stiffness": 1e3, "point": [2.25, 0.0]}],
        "point_loads": [{"disc": 0, "force": [0.0, 5.0], "point": [0.0, 0.27]}],
        "output": {"series_every": every},
    }


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("series")
    model = Model.from_dict(scene(), base_dir=out)
    outcome = run_to_directory(model, out, scene_path=out / "scene.yaml", handle_signals=False)
    assert outcome.status == "finished"
    return out, model


def test_the_collection_lists_every_frame_with_its_time_and_block(run):
    out, model = run
    entries = read_pvd(out / "series.pvd")
    steps = sorted({e["step"] for e in entries})
    assert steps == [0, 20, 40, 60]
    for e in entries:
        assert (out / e["file"]).is_file()
        assert e["time"] == pytest.approx(e["step"] * model.dt, rel=1e-15, abs=0)
    by_step = {s: [(e["part"], e["name"]) for e in entries if e["step"] == s] for s in steps}
    assert all(v == [(0, "discs"), (1, "contacts"), (2, "fixed_springs"), (3, "point_loads")]
               for v in by_step.values())
    root = ET.parse(out / "series.pvd").getroot()
    assert root.get("type") == "Collection"
    legend = json.loads((out / "series" / "legend.json").read_text())
    assert legend == {"material": ["rock", "soft"], "group": ["", "end", "striker"], "state": STATE_CODES}


def test_the_last_frame_equals_the_model_state(run):
    out, model = run
    s = model.state
    discs = meshio.read(out / "series" / "discs_000000060.vtu")
    assert discs.points.shape == (3, 3)
    np.testing.assert_array_equal(discs.points[:, :2], s.position)
    np.testing.assert_array_equal(discs.points[:, 2], 0.0)                  # glyph-ready: z = 0
    assert [c.type for c in discs.cells] == ["vertex"]
    assert set(discs.point_data) == set(DISC_FIELDS)
    for name, shape in DISC_FIELDS.items():
        assert discs.point_data[name].shape == (3, *shape), name
    pd = discs.point_data
    np.testing.assert_array_equal(pd["id"], [0, 1, 2])
    np.testing.assert_array_equal(pd["radius"], s.radius)
    np.testing.assert_array_equal(pd["current_radius"], s.radius * (1 + s.strain))
    np.testing.assert_array_equal(pd["velocity"][:, :2], s.velocity)
    np.testing.assert_array_equal(pd["velocity"][:, 2], 0.0)
    np.testing.assert_array_equal(pd["angular_velocity"], s.angular_velocity)
    np.testing.assert_array_equal(pd["rotation"], s.rotation)
    np.testing.assert_array_equal(pd["strain"], s.strain)
    np.testing.assert_array_equal(pd["strain_rate"], s.strain_rate)
    np.testing.assert_array_equal(pd["stress"], s.young * s.strain / (1 - s.poisson))
    np.testing.assert_array_equal(pd["material"], [0, 1, 1])                # rock, soft, soft
    np.testing.assert_array_equal(pd["group"], [2, 0, 1])                   # striker, "", end
    assert np.all(s.strain != 0) and np.all(s.rotation != 0)               # the values are not trivial

    contacts = meshio.read(out / "series" / "contacts_000000060.vtu")
    c = model.contacts
    assert [b.type for b in contacts.cells] == ["line"]
    np.testing.assert_array_equal(contacts.cells[0].data, c.pairs)
    np.testing.assert_array_equal(contacts.points[:, :2], s.position)      # lines join disc centres
    cd = {k: v[0] for k, v in contacts.cell_data.items()}
    assert set(cd) == set(CONTACT_FIELDS)
    np.testing.assert_array_equal(cd["normal_force"], c.normal_force)
    np.testing.assert_array_equal(cd["shear_force"], c.shear_force)
    np.testing.assert_array_equal(cd["penetration"], c.penetration)
    np.testing.assert_array_equal(cd["state"], [STATE_CODES[x] for x in c.state])
    np.testing.assert_array_equal(cd["disc_i"], c.pairs[:, 0])
    np.testing.assert_array_equal(cd["disc_j"], c.pairs[:, 1])

    springs = meshio.read(out / "series" / "fixed_springs_000000060.vtu")
    term = model.term("fixed_spring")
    ctx = model.context()
    line = springs.cells[0].data[0]
    np.testing.assert_array_equal(springs.points[line[0], :2], term.params["anchor"][0])
    np.testing.assert_array_equal(springs.points[line[1], :2], term.point(ctx)[0])
    np.testing.assert_array_equal(springs.cell_data["stretch"][0][0, :2], term.stretch(ctx)[0])
    np.testing.assert_array_equal(springs.cell_data["force"][0][0, :2],
                                  -term.params["stiffness"][0] * term.stretch(ctx)[0])
    np.testing.assert_array_equal(springs.cell_data["disc"][0], [2])

    loads = meshio.read(out / "series" / "point_loads_000000060.vtu")
    load = model.term("point_load")
    np.testing.assert_array_equal(loads.points[:, :2], load.point(ctx))
    np.testing.assert_array_equal(loads.point_data["force"][:, :2], [[0.0, 5.0]])
    np.testing.assert_array_equal(loads.point_data["disc"], [0])


def test_the_frames_follow_the_run(run):
    """Frame k holds the state after k steps: a model run for 20 steps matches frame 20,
    and frame 0 is the initial state; the contacts went through open, stick and slip."""
    out, _ = run
    first = Model.from_dict(scene(), base_dir=out)
    f0 = meshio.read(out / "series" / "discs_000000000.vtu")
    np.testing.assert_array_equal(f0.points[:, :2], first.state.position)
    first.run(20)
    f20 = meshio.read(out / "series" / "discs_000000020.vtu")
    np.testing.assert_array_equal(f20.points[:, :2], first.state.position)
    np.testing.assert_array_equal(f20.point_data["strain"], first.state.strain)
    states = set()
    for step in (20, 40, 60):
        states |= set(meshio.read(out / "series" / f"contacts_{step:09d}.vtu").cell_data["state"][0].tolist())
    assert states == set(STATE_CODES.values())


def test_no_series_unless_asked(tmp_path):
    data = scene()
    del data["output"]
    model = Model.from_dict(data, base_dir=tmp_path)
    run_to_directory(model, tmp_path, scene_path=tmp_path / "scene.yaml", handle_signals=False)
    assert not (tmp_path / "series.pvd").exists() and not (tmp_path / "series").exists()


def test_the_output_page_names_every_column_and_field():
    """docs/output.md documents every history column and every series array."""
    from ddaframe.output import HISTORY_COLUMNS
    from conftest import REPO
    page = (REPO / "docs" / "output.md").read_text()
    names = [n for n, _ in HISTORY_COLUMNS] + list(DISC_FIELDS) + list(CONTACT_FIELDS) + [
        "stiffness", "stretch", "force", "disc"]
    missing = [n for n in names if f"`{n}`" not in page]
    assert not missing
