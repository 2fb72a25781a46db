"""Tests of the scene schema, YAML loader and builder (ddaframe.scene)."""
from __future__ import annotations

import copy
import math
import textwrap
from pathlib import Path

import numpy as np
import pytest

from ddaframe.errors import PluginError, SceneError
from ddaframe.scene import build as build_module
from ddaframe.scene.build import build_scene, build_scene_from_file
from ddaframe.scene.loader import load_yaml
from ddaframe.scene.schema import Scene
from ddaframe.terms import Param, get_term, registry

SCENES = Path(build_module.__file__).resolve().parent.parent / "scenes"


def base_scene() -> dict:
    """A small valid scene: 1 explicit disc (group g) + a 2 x 3 lattice (group bed)."""
    return {
        "time": {"dt": 1e-4, "steps": 10},
        "materials": {
            "sand": {"density": 1.8, "young": 1.0e4, "poisson": 0.35},
            "rock": {"density": 2.0, "young": 1.0e6, "poisson": 0.25, "viscosity": 0.5},
        },
        "discs": [
            {"center": [0.0, 5.0], "radius": 0.5, "material": "rock", "group": "g"},
            {"square_lattice": {"origin": [0, 0], "rows": 2, "columns": 3, "radius": 0.5,
                                "material": "sand", "group": "bed"}},
        ],
        "fixed_springs": [{"group": "bed", "stiffness": 1.0e6}],
    }


def scene_error(data: dict) -> str:
    """The message of the SceneError that building ``data`` raises."""
    with pytest.raises(SceneError) as info:
        build_scene(data)
    return str(info.value)


def write(tmp_path: Path, text: str, name: str = "scene.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


#: a plugin damping law with a parameter of its own (restitution, in (0, 1], required)
VISCOUS_DAMPING = (Path(__file__).resolve().parents[2] / "plugins" / "viscous_damping"
                   / "ddaframe_viscous_damping.py")


@pytest.fixture
def own_registry():
    """The plugins a test loads leave the registry with it."""
    with registry.isolated():
        yield


def viscous_damping_scene(**parameters) -> dict:
    """base_scene with the plugin's damping law (loaded from its file) beside the normal
    law, given ``parameters``."""
    data = base_scene()
    data["plugins"] = [str(VISCOUS_DAMPING)]
    data["contact"] = {"normal": {"stiffness": 1e4},
                       "damping": {"law": "viscous_damping", "parameters": parameters}}
    return data


# ===================================================================== generators


def hexagonal_scene(rows: int, columns: int, **extra) -> dict:
    data = base_scene()
    data["fixed_springs"] = []
    data["discs"] = [{"hexagonal": {"origin": [-1.95, 0.1], "rows": rows, "columns": columns,
                                    "radius": 0.05, "material": "sand", **extra}}]
    return data


def test_hexagonal_alternating_rows_count_and_coordinates():
    built = build_scene(hexagonal_scene(10, 40))
    center = built.discs.center
    assert built.discs.count == 395
    # row 0: 40 discs from x = -1.95, spacing 2r = 0.1, at y = 0.1
    np.testing.assert_allclose(center[:40, 0], -1.95 + 0.1 * np.arange(40), atol=1e-12)
    np.testing.assert_allclose(center[:40, 1], 0.1)
    # row 1: 39 discs shifted by spacing / 2, one row height higher
    np.testing.assert_allclose(center[40:79, 0], -1.9 + 0.1 * np.arange(39), atol=1e-12)
    np.testing.assert_allclose(center[40:79, 1], 0.1 + 0.1 * math.sqrt(3) / 2)
    # row 2 again 40 discs at origin.x
    np.testing.assert_allclose(center[79, :], [-1.95, 0.1 + 2 * 0.1 * math.sqrt(3) / 2])
    # top row (k = 9, odd)
    np.testing.assert_allclose(center[-1, :], [1.9, 0.1 + 9 * 0.1 * math.sqrt(3) / 2])
    assert np.all(built.discs.radius == 0.05)


def test_hexagonal_same_rows_and_spacing():
    built = build_scene(hexagonal_scene(3, 4, alternate="same", spacing=0.2))
    assert built.discs.count == 12
    center = built.discs.center
    np.testing.assert_allclose(center[4:8, 0], -1.95 + 0.1 + 0.2 * np.arange(4))
    np.testing.assert_allclose(center[8, 1], 0.1 + 2 * 0.2 * math.sqrt(3) / 2)


def test_square_lattice_count_order_and_spacing():
    data = base_scene()
    data["discs"] = [{"square_lattice": {"origin": [1.0, 2.0], "rows": 9, "columns": 40,
                                         "radius": 0.05, "material": "sand", "group": "bed"}}]
    built = build_scene(data)
    assert built.discs.count == 360
    center = built.discs.center
    np.testing.assert_allclose(center[0], [1.0, 2.0])
    np.testing.assert_allclose(center[1], [1.1, 2.0])        # left to right
    np.testing.assert_allclose(center[40], [1.0, 2.1])       # then the next row up
    np.testing.assert_allclose(center[-1], [1.0 + 39 * 0.1, 2.0 + 8 * 0.1])

    data["discs"][0]["square_lattice"]["spacing"] = 0.3
    center = build_scene(data).discs.center
    np.testing.assert_allclose(center[41], [1.3, 2.3])


def test_row_direction_is_normalised_and_spaced():
    data = base_scene()
    data["fixed_springs"] = []
    data["discs"] = [{"row": {"start": [1.0, 1.0], "count": 4, "radius": 0.5, "material": "sand",
                              "direction": [0.0, 3.0], "spacing": 1.5}}]
    center = build_scene(data).discs.center
    np.testing.assert_allclose(center, [[1, 1], [1, 2.5], [1, 4], [1, 5.5]])

    data["discs"][0]["row"].pop("direction")
    data["discs"][0]["row"].pop("spacing")
    center = build_scene(data).discs.center
    np.testing.assert_allclose(center[:, 0], [1, 2, 3, 4])


def test_discs_keep_the_written_order_and_properties():
    data = base_scene()
    data["discs"][0].update(velocity=[1, 2], angular_velocity=3, strain=0.01, strain_rate=-0.5)
    discs = build_scene(data).discs
    assert discs.count == 7
    assert discs.group.tolist() == ["g"] + ["bed"] * 6
    assert discs.material.tolist() == [1] + [0] * 6          # rock is materials[1]
    np.testing.assert_allclose(discs.velocity[0], [1, 2])
    np.testing.assert_allclose(discs.velocity[1:], 0)
    assert discs.angular_velocity[0] == 3 and discs.strain[0] == 0.01 and discs.strain_rate[0] == -0.5
    assert discs.center.dtype == np.float64 and discs.radius.dtype == np.float64
    assert discs.material.dtype == np.int64
    assert discs.group.dtype.kind == "U"


# ========================================================== defaults and shorthands


def test_end_gives_steps():
    data = base_scene()
    data["time"] = {"dt": 1e-4, "end": 0.2}
    assert build_scene(data).steps == 2000
    data["time"] = {"dt": 0.3, "end": 1.0}
    assert build_scene(data).steps == 3


def test_defaults_are_filled():
    built = build_scene(base_scene())
    assert built.dt == 1e-4 and built.steps == 10
    assert built.gravity is None
    assert built.characteristic_length is None
    assert built.contact is None
    assert built.integrator == "shi"
    assert built.solver.name == "auto" and built.solver.tolerance == 1e-10
    assert built.solver.max_iterations == 1000
    assert (built.output.every, built.output.history, built.output.final_state) == (1, True, True)
    assert built.plugins == ()
    assert built.source is None
    assert built.materials.names == ("sand", "rock")
    np.testing.assert_allclose(built.materials.viscosity, [0.0, 0.5])
    assert built.point_loads.count == 0
    assert built.point_loads.point.shape == (0, 2)
    # raw: the validated scene with defaults filled
    assert built.raw["discs"][0]["velocity"] == [0.0, 0.0]
    assert built.raw["discs"][1]["square_lattice"]["spacing"] is None
    assert built.raw["integrator"] == {"name": "shi", "dynamics": 1.0, "rho_infinity": 0.0}
    assert built.raw["output"] == {"every": 1, "history": True, "final_state": True, "series_every": None}


def test_contact_defaults():
    data = base_scene()
    data["contact"] = {"normal": {"stiffness": 1e4}, "shear": {"friction": 0.5}}
    contact = build_scene(data).contact
    assert contact.normal.law == "normal_contact" and contact.normal.stiffness == 1e4
    assert contact.shear.law == "shear_contact" and contact.shear.friction == 0.5
    assert contact.shear.stiffness is None
    assert contact.detection.policy == "open_close"
    assert contact.detection.search_distance is None and contact.detection.max_iterations == 20


def test_contact_law_parameters_are_checked_and_held_as_floats(own_registry):
    data = viscous_damping_scene(restitution=1)
    data["contact"]["detection"] = {"policy": "paper", "search_distance": 0.01, "max_iterations": 5}
    contact = build_scene(data).contact
    assert contact.normal.law == "normal_contact" and contact.normal.parameters == {}
    assert contact.damping.law == "viscous_damping" and contact.damping.parameters == {"restitution": 1.0}
    assert type(contact.damping.parameters["restitution"]) is float
    assert contact.shear is None
    assert (contact.detection.policy, contact.detection.search_distance) == ("paper", 0.01)


@pytest.mark.parametrize("value", ["trapezoidal", {"name": "trapezoidal"}])
def test_integrator_string_or_mapping(value):
    data = base_scene()
    data["integrator"] = value
    assert build_scene(data).integrator == "trapezoidal"


def test_solver_string_or_mapping():
    data = base_scene()
    data["solver"] = "cg"
    solver = build_scene(data).solver
    assert (solver.name, solver.tolerance, solver.max_iterations) == ("cg", 1e-10, 1000)
    data["solver"] = {"name": "cg", "tolerance": 1e-8, "max_iterations": 50}
    solver = build_scene(data).solver
    assert (solver.name, solver.tolerance, solver.max_iterations) == ("cg", 1e-8, 50)


def test_gravity_zero_or_absent_is_none():
    data = base_scene()
    data["gravity"] = [0, 0]
    assert build_scene(data).gravity is None
    data["gravity"] = [0, -9.8]
    gravity = build_scene(data).gravity
    assert gravity.dtype == np.float64
    np.testing.assert_allclose(gravity, [0, -9.8])


def test_fixed_springs_selectors_and_modes():
    data = base_scene()
    data["fixed_springs"] = [
        {"group": "bed", "stiffness": 1e6},
        {"disc": 0, "stiffness": 2.0, "point": [0.5, 5.0], "mode": "increment"},
        {"discs": [2, 4], "stiffness": 3.0},
    ]
    built = build_scene(data)
    springs = built.fixed_springs
    assert springs.disc.tolist() == [1, 2, 3, 4, 5, 6, 0, 2, 4]
    np.testing.assert_allclose(springs.point[:6], built.discs.center[1:7])
    np.testing.assert_allclose(springs.point[6], [0.5, 5.0])
    np.testing.assert_allclose(springs.point[7:], built.discs.center[[2, 4]])
    assert springs.stiffness.tolist() == [1e6] * 6 + [2.0, 3.0, 3.0]
    assert springs.restoring.tolist() == [True] * 6 + [False, True, True]
    assert springs.restoring.dtype == bool and springs.disc.dtype == np.int64


def test_point_loads_default_to_the_centre():
    data = base_scene()
    data["point_loads"] = [{"disc": 0, "force": [0, -1]}, {"disc": 2, "point": [1, 1], "force": [2, 0]}]
    loads = build_scene(data).point_loads
    assert loads.disc.tolist() == [0, 2]
    np.testing.assert_allclose(loads.point, [[0, 5], [1, 1]])
    np.testing.assert_allclose(loads.force, [[0, -1], [2, 0]])


def test_plugins_paths_resolved_relative_to_scene_file(tmp_path, own_registry):
    (tmp_path / "laws").mkdir()
    (tmp_path / "laws" / "my_law.py").write_text("# plugin\n")
    data = base_scene()
    data["plugins"] = ["ddaframe_cundall_strack", "./laws/my_law.py"]
    built = build_scene(data, source=tmp_path / "scene.yaml")
    assert built.plugins == ("ddaframe_cundall_strack", str((tmp_path / "laws" / "my_law.py").resolve()))

    data["plugins"] = ["laws/missing.py"]
    with pytest.raises(SceneError, match=r"plugins\[0\].*'laws/missing.py'"):
        build_scene(data, source=tmp_path / "scene.yaml")


def test_input_files_are_every_file_the_scene_reads_with_its_sha256(tmp_path, own_registry):
    # guards: the identity of a run (what resume and sweep reuse compare) held the scene but
    # not the contents of its files, so an edited disc file, series, table or plugin passed
    import hashlib

    from ddaframe import Model
    from ddaframe.runner import run_to_directory
    first = base_scene()
    first["output"] = {"series_every": 5}
    (tmp_path / "run").mkdir()
    run_to_directory(Model.from_dict(first, base_dir=tmp_path), tmp_path / "run",
                     scene_path=tmp_path / "first.yaml", handle_signals=False)
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "discs.csv").write_text("x,y,radius,material\n0,20,0.5,rock\n")
    (tmp_path / "data" / "force.csv").write_text("time,value\n0,0\n1,-1\n")
    (tmp_path / "my_plugin.py").write_text("# registers nothing\n")
    data = base_scene()
    data["discs"] += [{"file": "data/discs.csv"}, {"series": {"path": "run", "frame": 0}}]
    data["point_loads"] = [{"disc": 0, "force": [0.0, {"table": {"file": "data/force.csv"}}]}]
    data["plugins"] = ["my_plugin.py"]
    built = build_scene(data, source=tmp_path / "scene.yaml")
    read = [tmp_path / "data" / "discs.csv", tmp_path / "run" / "series.pvd",
            tmp_path / "run" / "series" / "discs_000000000.vtu", tmp_path / "run" / "series" / "legend.json",
            tmp_path / "data" / "force.csv", tmp_path / "my_plugin.py"]
    assert built.input_files == {str(f.resolve()): hashlib.sha256(f.read_bytes()).hexdigest() for f in read}
    assert build_scene(base_scene()).input_files == {}


def test_scene_model_fields_have_descriptions():
    assert all(field.description for field in Scene.model_fields.values())
    assert "t/m^3" in Scene.model_json_schema()["$defs"]["Material"]["properties"]["density"]["description"]


# ================================================================== broken scenes


def _set(path, value):
    """A mutation setting data[path...] = value."""
    def mutate(data):
        node = data
        for part in path[:-1]:
            node = node[part]
        node[path[-1]] = value
    return mutate


def _drop(path):
    def mutate(data):
        node = data
        for part in path[:-1]:
            node = node[part]
        del node[path[-1]]
    return mutate


BROKEN = [
    # (id, mutation, field path in the message, value repr in the message)
    ("unknown top-level key", _set(["colour"], "red"), "colour", "'red'"),
    ("unknown nested key", _set(["time", "stepz"], 5), "time.stepz", "5"),
    ("unknown key in generator", _set(["discs", 1, "square_lattice", "colums"], 3),
     "discs[1].square_lattice.colums", "3"),
    ("negative radius", _set(["discs", 0, "radius"], -0.1), "discs[0].radius", "-0.1"),
    ("negative generator radius", _set(["discs", 1, "square_lattice", "radius"], -0.2),
     "discs[1].square_lattice.radius", "-0.2"),
    ("poisson = 1", _set(["materials", "sand", "poisson"], 1.0), "materials.sand.poisson", "1.0"),
    ("poisson = -1", _set(["materials", "sand", "poisson"], -1.0), "materials.sand.poisson", "-1.0"),
    ("missing material", _set(["discs", 0, "material"], "granite"), "discs[0].material", "'granite'"),
    ("missing generator material", _set(["discs", 1, "square_lattice", "material"], "clay"),
     "discs[1].square_lattice.material", "'clay'"),
    ("dt = 0", _set(["time", "dt"], 0.0), "time.dt", "0.0"),
    ("dt < 0", _set(["time", "dt"], -1e-4), "time.dt", "-0.0001"),
    ("NaN", _set(["materials", "sand", "young"], float("nan")), "materials.sand.young", "nan"),
    ("inf", _set(["discs", 0, "center"], [0.0, float("inf")]), "discs[0].center[1]", "inf"),
    ("bool for a number", _set(["materials", "rock", "density"], True), "materials.rock.density", "True"),
    ("string for a number", _set(["discs", 0, "radius"], "0.5"), "discs[0].radius", "'0.5'"),
    ("float for an int", _set(["discs", 1, "square_lattice", "rows"], 2.0),
     "discs[1].square_lattice.rows", "2.0"),
    ("unknown spring group", _set(["fixed_springs", 0, "group"], "lining"),
     "fixed_springs[0].group", "'lining'"),
    ("disc index out of range", _set(["fixed_springs", 0], {"disc": 7, "stiffness": 1.0}),
     "fixed_springs[0].disc", "7"),
    ("discs index out of range", _set(["fixed_springs", 0], {"discs": [0, -1], "stiffness": 1.0}),
     "fixed_springs[0].discs[1]", "-1"),
    ("point load out of range", _set(["point_loads"], [{"disc": 99, "force": [0, 1]}]),
     "point_loads[0].disc", "99"),
    ("two spring selectors", _set(["fixed_springs", 0, "disc"], 1), "fixed_springs[0]", "'disc': 1"),
    ("point with several discs", _set(["fixed_springs", 0, "point"], [0, 0]),
     "fixed_springs[0].point", "[0.0, 0.0]"),
    ("both steps and end", _set(["time", "end"], 1.0), "time", "'end': 1.0"),
    ("neither steps nor end", _drop(["time", "steps"]), "time", "{'dt': 0.0001}"),
    ("bad integrator", _set(["integrator"], "euler"), "integrator", "'euler'"),
    ("bad solver", _set(["solver"], {"name": "lu"}), "solver.name", "'lu'"),
    ("zero output every", _set(["output"], {"every": 0}), "output.every", "0"),
    # (below 1e-50 m a disc's r^4 / l^2 underflows: the first solve met a singular system)
    ("radius too small", _set(["discs", 0, "radius"], 1e-100), "discs[0]", "1e-100"),
    ("length scale too small", _set(["characteristic_length"], 1e-160), "characteristic_length", "1e-160"),
    # (an end of 1e-300 s under a tolerance made the first step's dt^2 zero: ZeroDivisionError)
    ("end below the smallest step", _set(["time"], {"dt": 1e-3, "end": 1e-300, "tolerance": 0.1}),
     "time.end", "1e-300"),
    ("disc entry not a mapping", _set(["discs", 0], 3), "discs[0]", "3"),
    ("misspelled generator", _set(["discs", 1], {"hexagnal": {"rows": 2}}), "discs[1]", "keys [hexagnal]"),
    ("zero direction", _set(["discs", 1], {"row": {"start": [0, 0], "count": 2, "radius": 1,
                                                   "material": "sand", "direction": [0, 0]}}),
     "discs[1].row.direction", "[0, 0]"),
    ("negative stiffness", _set(["fixed_springs", 0, "stiffness"], -5), "fixed_springs[0].stiffness", "-5"),
    ("strain <= -1", _set(["discs", 0, "strain"], -1.0), "discs[0].strain", "-1.0"),
    ("bad law parameter", _set(["contact"], {"normal": {"stiffness": 1, "parameters": {"k": [1]}}}),
     "contact.normal.parameters.k", "[1]"),
    ("empty discs", _set(["discs"], []), "discs", "[]"),
    ("round tolerance not above tolerance", _set(["contact"], {"normal": {"stiffness": 1},
                                                             "newton": {"tolerance": 1e-8, "round_tolerance": 1e-10}}),
     "contact.newton", "'round_tolerance': 1e-10"),
    ("no materials", _set(["materials"], {}), "materials", "{}"),
    # sizes whose products overflow a float, and counts beyond any run (they passed the
    # schema and raised OverflowError in the state or in round(end / dt))
    ("huge radius", _set(["discs", 0, "radius"], 1e160), "discs[0]", "1e+160"),
    ("huge generator radius", _set(["discs", 1, "square_lattice", "radius"], 1e60), "discs[1]", "1e+60"),
    ("huge length scale", _set(["characteristic_length"], 1e200), "characteristic_length", "1e+200"),
    ("end / dt beyond any run", _set(["time"], {"dt": 1e-12, "end": 1e300}), "time", "'end': 1e+300"),
    ("end below half a step", _set(["time"], {"dt": 1e-3, "end": 4e-4}), "time", "'end': 0.0004"),
    ("end of half a step", _set(["time"], {"dt": 1e-10, "end": 5e-11}), "time", "'end': 5e-11"),  # (round: 0)
    ("steps beyond any run", _set(["time", "steps"], 10**22), "time.steps", "10000000000000000000000"),
    ("cg cap beyond any run", _set(["solver"], {"name": "cg", "max_iterations": 10**20}),
     "solver.max_iterations", "100000000000000000000"),
    ("output every beyond any run", _set(["output"], {"every": 10**25}), "output.every", "10"),
    # a probe key its kind does not read (accepted and ignored before)
    ("probe key of another kind", _set(["probes"], [{"name": "e", "kind": "energy_balance", "reduce": "at",
                                                     "time": 0.1}]), "probes[0]", "'reduce': 'at'"),
    ("probe disc of a pair kind", _set(["probes"], [{"name": "r", "kind": "restitution", "discs": [0, 1],
                                                     "disc": 1}]), "probes[0]", "'disc': 1"),
]


@pytest.mark.parametrize("mutate, path, value", [b[1:] for b in BROKEN], ids=[b[0] for b in BROKEN])
def test_broken_scene_names_path_and_value(mutate, path, value):
    data = base_scene()
    mutate(data)
    message = scene_error(data)
    assert "\n" not in message
    assert message.startswith(path + ":") or message.startswith(path + " ("), message
    assert f"got {value}" in message or value in message.split("got ", 1)[1], message
    assert "allowed: " in message, message


def test_missing_material_lists_the_names():
    data = base_scene()
    data["discs"][0]["material"] = "granite"
    message = scene_error(data)
    assert "'sand'" in message and "'rock'" in message


def test_unknown_group_lists_the_groups():
    data = base_scene()
    data["fixed_springs"][0]["group"] = "lining"
    message = scene_error(data)
    assert "'bed'" in message and "'g'" in message


def test_out_of_range_gives_the_disc_count():
    data = base_scene()
    data["fixed_springs"] = [{"disc": 7, "stiffness": 1.0}]
    assert "[0, 7)" in scene_error(data)


def test_poisson_range_is_stated():
    data = base_scene()
    data["materials"]["sand"]["poisson"] = 1.5
    assert "> -1 and < 1" in scene_error(data)


def test_several_errors_are_counted():
    data = base_scene()
    data["discs"][0]["radius"] = -1
    data["time"]["dt"] = -1
    data["colour"] = 1
    message = scene_error(data)
    assert "\n" not in message
    assert message.endswith("(and 2 more errors)"), message


def test_missing_key_is_named():
    data = base_scene()
    del data["discs"][0]["radius"]
    message = scene_error(data)
    assert message.startswith("discs[0].radius: required key is missing"), message


def test_top_level_not_a_mapping():
    with pytest.raises(SceneError, match="mapping"):
        build_scene([1, 2])


# ====================================================== contact laws and parameters


def contact_scene(normal=None, shear=None) -> dict:
    """base_scene with ``contact`` (normal: stiffness 1e4 unless given)."""
    data = base_scene()
    data["contact"] = {"normal": normal or {"stiffness": 1e4}}
    if shear is not None:
        data["contact"]["shear"] = shear
    return data


LAW_MISTAKES = [
    # (id, scene, start of the message, value shown, text of what is allowed)
    ("shear parameter given twice (stiffness)",
     contact_scene(shear={"friction": 0.5, "parameters": {"stiffness": 5.0}}),
     "contact.shear.parameters.stiffness: given twice, also as contact.shear.stiffness "
     "(which defaults to contact.normal.stiffness)", "5.0", "contact.shear.stiffness alone"),
    ("shear parameter given twice (stiffness set)",
     contact_scene(shear={"friction": 0.5, "stiffness": 1e3, "parameters": {"stiffness": 5.0}}),
     "contact.shear.parameters.stiffness: given twice, also as contact.shear.stiffness;", "5.0",
     "contact.shear.stiffness alone"),
    ("shear parameter given twice (friction)",
     contact_scene(shear={"friction": 0.5, "parameters": {"friction": "high"}}),
     "contact.shear.parameters.friction: given twice, also as contact.shear.friction", "'high'",
     "contact.shear.friction alone (law 'shear_contact' has no other parameters)"),
    ("normal parameter given twice", contact_scene(normal={"stiffness": 1e4, "parameters": {"stiffness": 2}}),
     "contact.normal.parameters.stiffness: given twice, also as contact.normal.stiffness", "2",
     "contact.normal.stiffness alone"),
    ("unknown normal parameter", contact_scene(normal={"stiffness": 1e4, "parameters": {"friction": "high"}}),
     "contact.normal.parameters.friction: unknown parameter of law 'normal_contact'", "'high'",
     "none (law 'normal_contact' takes only contact.normal.stiffness)"),
    ("unknown shear parameter", contact_scene(shear={"law": "coulomb_friction", "friction": 0.5,
                                                     "parameters": {"k": 1.0}}),
     "contact.shear.parameters.k: unknown parameter of law 'coulomb_friction'", "1.0",
     "none (law 'coulomb_friction' takes only contact.shear.friction and contact.shear.stiffness)"),
    ("unknown normal law", contact_scene(normal={"law": "nope", "stiffness": 1e4}),
     "contact.normal.law: unknown contact law", "'nope'", "one of 'normal_contact'"),
    ("unknown shear law", contact_scene(shear={"law": "nope", "friction": 0.0}),
     "contact.shear.law: unknown contact law", "'nope'", "'coulomb_friction'"),
    ("shear law as the normal law", contact_scene(normal={"law": "shear_contact", "stiffness": 1e4}),
     "contact.normal.law: a shear law, not a normal contact law", "'shear_contact'", "one of 'normal_contact'"),
    ("normal law as the shear law", contact_scene(shear={"law": "normal_contact", "friction": 0.5}),
     "contact.shear.law: a normal law, not a shear (tangential) contact law", "'normal_contact'",
     "'shear_contact'"),
    ("body term as the normal law", contact_scene(normal={"law": "elastic", "stiffness": 1e4}),
     "contact.normal.law: a disc term, not a normal contact law", "'elastic'", "'normal_contact'"),
]


@pytest.mark.parametrize("data, start, value, allowed", [m[1:] for m in LAW_MISTAKES],
                         ids=[m[0] for m in LAW_MISTAKES])
def test_contact_law_mistakes_are_one_line_errors(data, start, value, allowed):
    message = scene_error(copy.deepcopy(data))
    assert "\n" not in message
    assert message.startswith(start), message
    assert f"; got {value}; allowed: " in message, message
    assert allowed in message.split("; allowed: ", 1)[1], message


RESTITUTION = "number > 0 and <= 1"      # what the plugin's Param allows
PLUGIN_PARAMETER_MISTAKES = [
    # (id, parameters, problem, value shown, allowed (None: the schema's text))
    ("not a number", {"restitution": "high"}, "must be a number", "'high'", RESTITUTION),
    ("numeric string", {"restitution": "0.5"}, "must be a number", "'0.5'", RESTITUTION),
    ("above the range", {"restitution": 1.5}, "must be <= 1", "1.5", RESTITUTION),
    ("at the open low end", {"restitution": 0}, "must be > 0", "0", RESTITUTION),
    ("below the range", {"restitution": -0.5}, "must be > 0", "-0.5", RESTITUTION),
    ("integer beyond floats", {"restitution": 10**400}, "must be a finite number", "1000", RESTITUTION),
    ("inf (refused by the schema)", {"restitution": math.inf}, "must be a finite number", "inf", None),
]


@pytest.mark.parametrize("parameters, problem, value, allowed", [m[1:] for m in PLUGIN_PARAMETER_MISTAKES],
                         ids=[m[0] for m in PLUGIN_PARAMETER_MISTAKES])
def test_a_plugin_laws_parameter_is_checked_against_its_declaration(own_registry, parameters, problem,
                                                                     value, allowed):
    message = scene_error(viscous_damping_scene(**parameters))
    assert message.startswith(f"contact.damping.parameters.restitution: {problem}; got {value}"), message
    assert "\n" not in message and "; allowed: " in message
    if allowed is not None:
        assert message.endswith(f"; allowed: {allowed}"), message


def test_unknown_parameter_of_a_plugin_law_lists_its_own(own_registry):
    message = scene_error(viscous_damping_scene(restitutoin=0.5))
    assert message == ("contact.damping.parameters.restitutoin: unknown parameter of law 'viscous_damping'; "
                       "got 0.5; allowed: restitution"), message


def test_required_parameter_of_a_plugin_law(own_registry):
    message = scene_error(viscous_damping_scene())
    assert message.startswith("contact.damping.parameters: required parameter 'restitution' of law "
                              "'viscous_damping' is missing (coefficient of restitution"), message
    assert message.endswith("; got no keys; allowed: restitution: number > 0 and <= 1"), message


def test_a_plugin_law_is_found_only_through_the_scenes_plugins(own_registry):
    data = viscous_damping_scene(restitution=0.5)
    del data["plugins"]
    assert scene_error(data).startswith("contact.damping.law: unknown contact law; got 'viscous_damping'")


def test_the_slots_own_keys_are_checked_against_the_laws_ranges(tmp_path, own_registry):
    path = tmp_path / "capped.py"
    path.write_text(textwrap.dedent('''
        from ddaframe.terms import Param, ShearLaw, register
        @register
        class Capped(ShearLaw):
            """Pi K F"""
            name = "capped_friction_for_test"
            parameters = {**ShearLaw.parameters, "friction": Param("mu", low=0.0, high=1.0)}
    '''))
    data = contact_scene(shear={"law": "capped_friction_for_test", "friction": 1.5})
    data["plugins"] = [str(path)]
    assert scene_error(data) == ("contact.shear.friction: must be <= 1; got 1.5; "
                                 "allowed: number >= 0 and <= 1")


def test_a_law_that_does_not_take_the_slots_key(tmp_path, own_registry):
    path = tmp_path / "bare.py"
    path.write_text(textwrap.dedent('''
        from ddaframe.terms import NormalContact, register
        @register
        class Bare(NormalContact):
            """Pi K F"""
            name = "bare_normal_for_test"
            parameters = {}
    '''))
    data = contact_scene(normal={"law": "bare_normal_for_test"})
    data["plugins"] = [str(path)]
    # refused where it is registered, whatever the scene gives (the scene's error said
    # contact.normal.stiffness gives it, also to a scene without that key)
    assert scene_error(data).startswith("plugins[0]: register: contact law 'bare_normal_for_test' takes "
                                        "'stiffness' from its slot (slot_keys) but declares no parameter")


@pytest.mark.parametrize("source, problem", [
    ("raise RuntimeError('boom')\n", "cannot load it: RuntimeError: boom"),
    # (sys.exit at import ended ddaframe with that status and no message)
    ("import sys\nsys.exit(3)\n", "cannot load it: it called sys.exit(3) when imported"),
    # two classes of one file under one name: the second was dropped without a word
    ("from ddaframe.terms import NormalContact, register\n"
     "@register\nclass A(NormalContact):\n    \"\"\"Pi K F as normal_contact.\"\"\"\n    name = 'twice_for_test'\n"
     "@register\nclass B(NormalContact):\n    \"\"\"Pi K F as normal_contact.\"\"\"\n    name = 'twice_for_test'\n",
     "term name 'twice_for_test' is already registered by"),
    ("from ddaframe.terms import NormalContact, register\n"
     "@register\nclass Clash(NormalContact):\n    \"\"\"Pi K F as normal_contact.\"\"\"\n    name = 'normal_contact'\n",
     "term name 'normal_contact' is already registered by"),
])
def test_a_plugin_that_fails_to_load_names_its_entry(tmp_path, own_registry, source, problem):
    (tmp_path / "broken.py").write_text(source)
    data = base_scene()
    data["plugins"] = ["ddaframe_cundall_strack", "broken.py"]
    with pytest.raises(PluginError) as info:
        build_scene(data, source=tmp_path / "scene.yaml")
    message = str(info.value)
    assert message.startswith(f"scene.yaml: plugins[1]: {problem}"), message
    assert "; got 'broken.py'; allowed: " in message and "\n" not in message


def test_a_missing_plugin_module_names_its_entry(own_registry):
    data = base_scene()
    data["plugins"] = ["no_such_plugin_module_for_test"]
    with pytest.raises(PluginError, match=r"^plugins\[0\]: cannot load it: ModuleNotFoundError: .*"
                                          r"got 'no_such_plugin_module_for_test'"):
        build_scene(data)


def test_contact_law_errors_carry_the_yaml_line(tmp_path, own_registry):
    text = SCENE_YAML + textwrap.dedent(f"""\
        plugins: ['{VISCOUS_DAMPING}']
        contact:
          normal:
            stiffness: 1.0e+4
          damping:
            law: viscous_damping
            parameters:
              restitution: 2
          shear:
            friction: 0.5
        """)
    lines = {number: line for number, line in enumerate(text.splitlines(), 1)}
    restitution = next(n for n, line in lines.items() if "restitution:" in line)
    with pytest.raises(SceneError) as info:
        build_scene_from_file(write(tmp_path, text, "case.yaml"))
    assert str(info.value) == (f"case.yaml: contact.damping.parameters.restitution (line {restitution}): "
                               f"must be <= 1; got 2; allowed: number > 0 and <= 1")
    law = restitution - 2
    with pytest.raises(SceneError, match=rf"^case\.yaml: contact\.damping\.law \(line {law}\): unknown"):
        build_scene_from_file(write(tmp_path, text.replace("law: viscous_damping", "law: viscous"), "case.yaml"))
    shear = restitution + 1
    with pytest.raises(SceneError, match=rf"^case\.yaml: contact\.shear\.parameters\.stiffness \(line {shear + 2}\): "
                                         r"given twice"):
        build_scene_from_file(write(tmp_path, text.replace("restitution: 2", "restitution: 0.5")
                                    + "    parameters: {stiffness: 5.0}\n", "case.yaml"))


def test_python_terms_and_the_builder_share_the_parameter_check(own_registry):
    """Term.resolve_parameters (terms built from Python) says what the builder says."""
    message = scene_error(viscous_damping_scene(restitution=1.5))
    with pytest.raises(SceneError) as info:
        get_term("viscous_damping")(restitution=1.5)
    assert str(info.value) == "term 'viscous_damping': parameter 'restitution' must be <= 1; got 1.5; " \
                              "allowed: number > 0 and <= 1"
    assert message.split(": ", 1)[1] == str(info.value).split("'restitution' ", 1)[1]
    with pytest.raises(SceneError, match=r"parameter 'stiffness' must be a number; got 'high'; allowed: number > 0$"):
        get_term("normal_contact")(stiffness="high")
    with pytest.raises(SceneError, match=r"must be a list of 2 numbers, not of shape \(3,\)"):
        get_term("body_force")(gravity=[0.0, -9.8, 0.0])


@pytest.mark.parametrize("param, value, expected", [
    (Param("d", low=0.0), 0.0, None),
    (Param("d", low=0.0), True, ("must be a number", "number >= 0")),
    (Param("d", low=0.0, open_low=True, high=1.0), 1.0, None),
    (Param("d", low=0.0, open_low=True, high=1.0), float("nan"), ("must be a finite number", "number > 0 and <= 1")),
    (Param("d"), [1.0], ("must be a single number, not of shape (1,)", "number")),
    (Param("d", low=0.0, per_entity=True), [1.0, 2.0], None),
    (Param("d", low=0.0, per_entity=True), [1.0, -2.0], ("must be >= 0", "number >= 0, or one such value per entity")),
    (Param("d", shape=(2,)), [1, 2], None),
    (Param("d", shape=(2,)), None, ("must be a number", "list of 2 numbers")),
])
def test_param_check(param, value, expected):
    assert param.check(value) == expected


# ============================================================== YAML files, lines

SCENE_YAML = """\
time: {dt: 1.0e-4, steps: 10}
materials:
  sand: {density: 1.8, young: 1.0e4, poisson: 0.35}
discs:
  - center: [0, 0]
    radius: 0.5
    material: sand
  - hexagonal:
      origin: [0, 1]
      rows: 2
      columns: 3
      radius: 0.05
      material: sand
"""


def test_yaml_file_builds_and_reads_exponents_as_floats(tmp_path):
    path = write(tmp_path, SCENE_YAML)
    data, lines = load_yaml(path)
    assert data["materials"]["sand"]["young"] == 1.0e4       # plain YAML 1.1 would give a string
    assert lines[("discs", 1, "hexagonal", "radius")] == 12
    assert lines[("discs", 0)] == 5
    built = build_scene_from_file(path)
    assert built.discs.count == 1 + 3 + 2
    assert built.source == path.resolve()


def test_line_numbers_in_errors(tmp_path):
    path = write(tmp_path, SCENE_YAML.replace("radius: 0.05", "radius: -0.05"), "case2.yaml")
    with pytest.raises(SceneError) as info:
        build_scene_from_file(path)
    assert str(info.value).startswith("case2.yaml: discs[1].hexagonal.radius (line 12): "), str(info.value)
    assert "-0.05" in str(info.value)


def test_line_numbers_for_reference_errors(tmp_path):
    path = write(tmp_path, SCENE_YAML.replace("    material: sand\n  - hex", "    material: gold\n  - hex"))
    with pytest.raises(SceneError, match=r"^scene\.yaml: discs\[0\]\.material \(line 7\): .*'gold'"):
        build_scene_from_file(path)


def test_line_number_of_unknown_key(tmp_path):
    path = write(tmp_path, SCENE_YAML + "colour: red\n")
    with pytest.raises(SceneError, match=r"^scene\.yaml: colour \(line 14\): unknown key; got 'red'"):
        build_scene_from_file(path)


def test_yaml_nan_and_inf_are_rejected(tmp_path):
    path = write(tmp_path, SCENE_YAML.replace("young: 1.0e4", "young: .nan"))
    with pytest.raises(SceneError, match=r"materials\.sand\.young \(line 3\).*got nan"):
        build_scene_from_file(path)
    path = write(tmp_path, SCENE_YAML.replace("radius: 0.5", "radius: .inf"))
    with pytest.raises(SceneError, match=r"discs\[0\]\.radius \(line 6\).*got inf"):
        build_scene_from_file(path)


def test_yaml_bool_for_number_is_rejected(tmp_path):
    path = write(tmp_path, SCENE_YAML.replace("steps: 10", "steps: yes"))
    with pytest.raises(SceneError, match=r"time\.steps \(line 1\).*got True"):
        build_scene_from_file(path)


def test_duplicate_keys_are_errors(tmp_path):
    path = write(tmp_path, SCENE_YAML.replace("    radius: 0.5\n", "    radius: 0.5\n    radius: 0.7\n"))
    with pytest.raises(SceneError) as info:
        load_yaml(path)
    message = str(info.value)
    assert "\n" not in message
    assert "duplicate key 'radius'" in message and "line 7" in message and "line 6" in message

    path = write(tmp_path, SCENE_YAML + "time: {dt: 1.0, steps: 1}\n")
    with pytest.raises(SceneError, match=r"line 14: .*duplicate key 'time'"):
        build_scene_from_file(path)


def test_unsafe_tags_are_rejected_not_executed(tmp_path):
    marker = tmp_path / "pwned"
    path = write(tmp_path, f'time: !!python/object/apply:os.system ["touch {marker}"]\n')
    with pytest.raises(SceneError) as info:
        load_yaml(path)
    assert "\n" not in str(info.value) and "line 1" in str(info.value)
    assert not marker.exists()

    path = write(tmp_path, "time: !!python/name:os.system\n")
    with pytest.raises(SceneError):
        build_scene_from_file(path)


def test_yaml_syntax_error(tmp_path):
    path = write(tmp_path, "time: {dt: 1.0\nmaterials: [\n")
    with pytest.raises(SceneError) as info:
        load_yaml(path)
    message = str(info.value)
    assert message.startswith("scene.yaml: line ") and "YAML syntax error" in message
    assert "\n" not in message


@pytest.mark.parametrize("text", ["- 1\n- 2\n", "", "just a string\n"])
def test_top_level_must_be_a_mapping(tmp_path, text):
    with pytest.raises(SceneError, match="^scene.yaml: .*mapping"):
        load_yaml(write(tmp_path, text))


def test_unreadable_file(tmp_path):
    with pytest.raises(SceneError, match="^missing.yaml: cannot read"):
        load_yaml(tmp_path / "missing.yaml")


# ================================================================ bundled scenes


@pytest.mark.parametrize("name", ["rockfall_case2.yaml", "wave_1d.yaml", "two_disc_collision.yaml"])
def test_bundled_scenes_build(name):
    built = build_scene_from_file(SCENES / name)
    assert built.discs.count >= 2
    assert built.contact is not None


def test_rockfall_case2():
    built = build_scene_from_file(SCENES / "rockfall_case2.yaml")
    discs = built.discs
    sand = np.flatnonzero(discs.group == "sand")
    lining = np.flatnonzero(discs.group == "lining")
    rock = np.flatnonzero(discs.group == "rock")
    assert (len(sand), len(lining), len(rock), discs.count) == (395, 40, 1, 436)
    center = discs.center
    # the bed spans x in [-2, 2], the bottom sand row touches the lining
    np.testing.assert_allclose(center[sand, 0].min() - 0.05, -2.0)
    np.testing.assert_allclose(center[sand, 0].max() + 0.05, 2.0)
    np.testing.assert_allclose(center[lining, 1], 0.0)
    np.testing.assert_allclose(center[sand, 1].min() - center[lining, 1].max(), 0.1)
    # the rock (radius 0.3, falling at 10 m/s) touches the top sand row
    r = rock[0]
    assert discs.radius[r] == 0.3
    np.testing.assert_allclose(discs.velocity[r], [0, -10])
    top = sand[np.isclose(center[sand, 1], center[sand, 1].max())]
    gap = np.hypot(*(center[top] - center[r]).T).min() - (0.3 + 0.05)
    assert abs(gap) < 1e-9
    # springs: every lining disc plus the leftmost / rightmost sand disc of every row
    springs = built.fixed_springs
    assert np.all(springs.stiffness == 1e6)
    edges = []
    for y in np.unique(np.round(center[sand, 1], 9)):
        row = sand[np.isclose(center[sand, 1], y)]
        edges += [row[np.argmin(center[row, 0])], row[np.argmax(center[row, 0])]]
    assert sorted(springs.disc.tolist()) == sorted(lining.tolist() + edges)
    # materials and settings from the paper
    names = built.materials.names
    assert built.materials.young[names.index("lining")] == 3.0e6
    assert built.materials.density[names.index("sand")] == 1.8
    np.testing.assert_allclose(built.gravity, [0, -9.8])
    assert built.contact.shear.friction == 0.5 and built.contact.shear.stiffness is None
    assert (built.dt, built.steps, built.output.every) == (1e-4, 100, 10)


def test_wave_1d():
    built = build_scene_from_file(SCENES / "wave_1d.yaml")
    assert built.discs.count == 12
    assert built.steps == 2000 and built.gravity is None and built.contact.shear is None
    np.testing.assert_allclose(built.discs.center[:, 0], np.arange(12.0))
    np.testing.assert_allclose(built.discs.velocity[0], [3, 0])
    assert built.materials.young[built.discs.material[0]] == 1e5


def test_two_disc_collision():
    built = build_scene_from_file(SCENES / "two_disc_collision.yaml")
    assert built.discs.count == 2 and built.steps == 500
    np.testing.assert_allclose(built.discs.center, [[0, 0], [1, 0]])
    np.testing.assert_allclose(built.discs.velocity, [[1, 0], [0, 0]])
    assert built.contact.shear is None and built.gravity is None


def test_base_scene_copy_is_independent():
    # guard for the helpers above: mutations must not leak between tests
    data = base_scene()
    other = copy.deepcopy(data)
    data["time"]["dt"] = -1
    assert other["time"]["dt"] == 1e-4


# ------------------------------------------------- per-material-pair law parameters


def pairs_scene(pairs, shear=None) -> dict:
    data = contact_scene(shear=shear if shear is not None else {"friction": 0.5})
    data["materials"]["soft"] = dict(next(iter(data["materials"].values())))
    data["contact"]["pairs"] = pairs
    return data


@pytest.mark.parametrize("pairs, shear, message", [
    ([{"materials": ["sand", "mud"], "shear": {"friction": 0.1}}], None,
     "contact.pairs[0].materials[1]: unknown material; got 'mud'"),
    ([{"materials": ["sand", "soft"], "shear": {"friction": 0.1}},
      {"materials": ["soft", "sand"], "normal": {"stiffness": 1e3}}], None,
     "contact.pairs[1].materials: material pair listed twice (also contact.pairs[0])"),
    ([{"materials": ["sand", "soft"], "rolling": {"friction": 0.1}}], None,
     "contact.pairs[0].rolling: contact.rolling has no law to take these parameters"),
    ([{"materials": ["sand", "soft"], "shear": {"friction": 0.1}}], {"friction": 0.0},
     "contact.pairs[0].shear: contact.shear.friction is 0, so there is no shear law"),
    ([{"materials": ["sand", "soft"], "shear": {"law": "coulomb_friction"}}], None,
     "contact.pairs[0].shear.law: a material pair takes the slot's law with other parameters"),
    ([{"materials": ["sand", "soft"], "shear": {"frction": 0.1}}], None,
     "contact.pairs[0].shear.frction: not a parameter of law 'shear_contact'; got 0.1; allowed: friction, stiffness"),
    ([{"materials": ["sand", "soft"], "normal": {"stiffness": -1.0}}], None,
     "contact.pairs[0].normal.stiffness: must be > 0; got -1.0"),
])
def test_material_pair_mistakes_are_one_line_errors(pairs, shear, message):
    assert scene_error(pairs_scene(pairs, shear)).startswith(message)


def test_tangential_is_the_other_name_of_the_shear_slot(tmp_path):
    """LAMMPS and LIGGGHTS call the slot tangential: the same scene either way, and both at
    once is a one-line error; errors inside it keep their YAML line."""
    shear = contact_scene(shear={"law": "coulomb_friction", "friction": 0.4})
    tangential = contact_scene()
    tangential["contact"]["tangential"] = {"law": "coulomb_friction", "friction": 0.4}
    assert build_scene(shear).contact == build_scene(tangential).contact
    both = contact_scene(shear={"friction": 0.4})
    both["contact"]["tangential"] = {"friction": 0.4}
    assert scene_error(both).startswith("contact.tangential: given beside shear: they are one slot")
    path = write(tmp_path, "time: {dt: 1.0e-4, steps: 2}\n"
                 "materials: {m: {density: 1.0, young: 1.0e+4, poisson: 0.3}}\n"
                 "discs: [{center: [0, 0], radius: 0.5, material: m}]\n"
                 "contact:\n  normal: {stiffness: 1.0e+4}\n  tangential: {friction: -1}\n")
    with pytest.raises(SceneError, match=r"contact.shear.friction \(line 6\)"):
        build_scene_from_file(path)


@pytest.mark.parametrize("name", ["rockfall_case2.yaml", "slope_rockfall.yaml", "two_disc_collision.yaml"])
def test_a_resolved_scene_is_a_valid_scene(name, tmp_path):
    """scene.raw (scene.resolved.json, and the scene a checkpoint resumes from) has every
    default filled in and validates again to itself; with inline tables of a load, a wall
    motion and a prescribed motion too (their column names, defaults, are then set)."""
    import json

    from ddaframe.scene.build import build_scene, build_scene_from_file
    path = Path(__file__).resolve().parents[2] / "ddaframe" / "scenes" / name
    raw = json.loads(json.dumps(build_scene_from_file(path).raw))
    assert json.loads(json.dumps(build_scene(raw, source=path).raw)) == raw
    table = {"table": {"times": [0.0, 0.1], "values": [0.0, -1.0]}}
    data = base_scene()
    data["point_loads"] = [{"disc": 0, "force": [0.0, table]}]
    data["walls"] = [{"points": [[-5, -1], [5, -1]], "material": "sand", "motion": {"velocity": [table, 0.0]}}]
    data["prescribed_motion"] = [{"disc": 0, "velocity": [table, 0.0]}]
    raw = json.loads(json.dumps(build_scene(data).raw))
    assert json.loads(json.dumps(build_scene(raw).raw)) == raw


def test_centres_far_from_the_origin_warn():
    """A disc at x = 1e16 m, where floats are 2 m apart, did not move at 1 m/s, and nothing
    said so; the scene warns from a float spacing of 1e-6 of the smallest radius (at
    x = 1e5 m it is 1.5e-11 m: silent)."""
    from ddaframe import Model
    scene = {"time": {"dt": 1e-2, "steps": 100},
             "materials": {"m": {"density": 1.0, "young": 1e4, "poisson": 0.3}},
             "discs": [{"center": [1e16, 0.0], "radius": 0.5, "material": "m", "velocity": [1.0, 0.0]}]}
    m = Model.from_dict(scene)
    [warning] = [w for w in m.scene.warnings if "from the origin" in w]
    assert "floats are 2 m apart (4 of the smallest radius, 0.5 m)" in warning
    m.run()
    assert m.state.position[0, 0] == 1e16                         # what the warning is about
    scene["discs"][0]["center"] = [1e5, 0.0]
    assert not any("from the origin" in w for w in Model.from_dict(scene).scene.warnings)


def test_a_scene_of_numpy_values_builds():
    """A scene built in Python from numpy values (np.int64 steps, an array centre, a float32
    radius) was refused as 'wrong type (int64)'; numpy's numbers and arrays are taken as
    Python's."""
    from ddaframe import Model
    scene = {"time": {"dt": np.float64(1e-3), "steps": np.int64(10)},
             "materials": {"m": {"density": 1.0, "young": 1e4, "poisson": 0.3}},
             "discs": [{"center": np.array([0.0, 1.0]), "radius": np.float32(0.5), "material": "m"}]}
    m = Model.from_dict(scene)
    assert m.scene.steps == 10 and m.state.position.tolist() == [[0.0, 1.0]] and m.state.radius[0] == 0.5


def test_a_value_that_contains_itself_is_one_line_naming_it(tmp_path):
    """A YAML alias inside its own anchor (``probes: &p [*p]``) or a dict put into itself
    gave a RecursionError traceback; it is now a one-line SceneError at its path. The same
    anchor used twice, side by side, is no cycle and builds."""
    from conftest import SMALL_SCENE_YAML, run_cli, small_scene
    scene = tmp_path / "cyclic.yaml"
    scene.write_text(SMALL_SCENE_YAML + "probes: &p [*p]\n")
    proc = run_cli("check", scene)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert "cyclic.yaml: probes[0] (line 9): the value contains itself" in proc.stderr
    data = small_scene()
    data["materials"]["rock"]["self"] = data["materials"]["rock"]
    with pytest.raises(SceneError, match=r"^materials\.rock\.self: the value contains itself"):
        build_scene(data)
    shared = tmp_path / "shared.yaml"
    shared.write_text(SMALL_SCENE_YAML.replace("material: rock, velocity: [1.0, 0.0]}",
                                               "material: rock, velocity: &v [1.0, 0.0]}")
                      .replace("{center: [1.0, 0.0], radius: 0.5, material: rock}",
                               "{center: [1.0, 0.0], radius: 0.5, material: rock, velocity: *v}"))
    assert run_cli("check", shared).returncode == 0


def test_the_allowed_text_of_terms_and_of_law_parameters_is_theirs():
    """A wrong type for ``terms:`` said what the discs allow (the schema's only other union);
    a law parameter of a wrong type said 'finite number or string', and a string is refused
    (with the law's range) a step later."""
    from conftest import small_scene
    data = small_scene()
    data["terms"] = ["a", "b"]
    with pytest.raises(SceneError) as err:
        build_scene(data)
    assert str(err.value).endswith("allowed: mapping (at least 0 entries) of names to: mapping (at "
                                   "least 0 entries) of names to: finite number"), str(err.value)
    data = small_scene()
    data["contact"]["normal"]["parameters"] = {"stiffness": True}
    with pytest.raises(SceneError) as err:
        build_scene(data)
    assert "allowed: a finite number (in the range its law or term declares)" in str(err.value)
    assert "string" not in str(err.value)


def test_a_base_60_number_of_yaml_1_1_is_the_string_it_is(tmp_path):
    """YAML 1.1 reads ``1:30`` as 90 (base 60): ``steps: 1:30`` ran 90 steps without a
    word. It is a string, as in YAML 1.2, so a count refuses it, and a name keeps it."""
    from conftest import SMALL_SCENE_YAML
    scene = tmp_path / "s.yaml"
    scene.write_text(SMALL_SCENE_YAML.replace("steps: 5", "steps: 1:30"))
    with pytest.raises(SceneError, match=r"time\.steps \(line 1\): wrong type \(str\); got '1:30'"):
        build_scene_from_file(scene)
    scene.write_text(SMALL_SCENE_YAML.replace("material: rock}", "material: rock, group: 1:30}"))
    assert build_scene_from_file(scene).discs.group[1] == "1:30"


def test_a_key_that_is_not_a_string_and_a_file_that_is_not_utf8_say_what_is_allowed(tmp_path):
    """The two said what was wrong, not what is allowed."""
    from conftest import small_scene
    data = small_scene()
    data[5] = 1
    with pytest.raises(SceneError, match=r"^\[5\]: a key must be a string; got 5; allowed: string keys$"):
        build_scene(data)
    scene = tmp_path / "latin.yaml"
    scene.write_bytes(b"time: {dt: 1.0e-4, steps: 3}\n# caf\xe9\n")
    with pytest.raises(SceneError, match=r"cannot read the scene file: .*; allowed: a readable UTF-8 text file"):
        build_scene_from_file(scene)


def test_a_rho_infinity_that_its_integrator_does_not_use_warns():
    """integrator.rho_infinity under an integrator that does not use it did nothing, and
    nothing said so (probes refuse keys that would do nothing)."""
    from conftest import small_scene
    data = small_scene()
    data["integrator"] = {"name": "trapezoidal", "rho_infinity": 0.5}
    assert any("integrator.rho_infinity = 0.5 does nothing under trapezoidal" in w
               for w in build_scene(data).warnings)
    for integrator in ({"name": "generalized_alpha", "rho_infinity": 0.5}, {"name": "trapezoidal"}):
        data["integrator"] = integrator
        assert not any("rho_infinity" in w for w in build_scene(data).warnings)
