"""The contact_force probe: the resultant contact force on a group of discs (or one disc).

A rigid disc rolls without slipping down a 20 degree slope (a wall, or the side of a large
fixed disc), so its contact force is known in closed form: the normal force m g cos(theta)
and the static friction (1/3) m g sin(theta) up the slope (a = 2/3 g sin(theta) for I =
m r^2 / 2). It starts at its static overlap, so only its tangential spring rings; the
probes take the mean over the second half of the run. Measured against the closed form:
1.2e-4 (x) and 4.4e-5 (y) of the force on the wall slope; the tests allow 1e-3 (the
ringing that the mean leaves, which a wrong sign or a missing shear force exceeds by
orders: the shear force is 8 % of the magnitude)."""
import numpy as np
import pytest

from ddaframe import Model
from ddaframe.errors import SceneError
from ddaframe.probes import ProbeRecorder

G, THETA, R, KN = 9.81, np.radians(20.0), 0.5, 1e6
MASS = 2.0 * np.pi * R * R            # density 2, radius 0.5
UP = np.array([np.cos(THETA), np.sin(THETA)])
NORMAL = np.array([-np.sin(THETA), np.cos(THETA)])
EXPECTED = MASS * G * np.cos(THETA) * NORMAL + (MASS * G * np.sin(THETA) / 3) * UP
MATERIALS = {"s": {"density": 2.0, "young": 1e5, "poisson": 0.3, "rigid": True}}
CONTACT = {"normal": {"stiffness": KN}, "shear": {"law": "cundall_strack", "friction": 0.5, "stiffness": KN}}


def _mean(name, **select):
    return {"name": name, "kind": "contact_force", "reduce": "mean_from", "time": 0.25, **select}


def _run(scene) -> tuple[Model, dict]:
    m = Model.from_dict(scene)
    rec = ProbeRecorder(m)
    m.run(callback=rec)
    assert set(m.contacts.state[m.contacts.state != "open"]) == {"stick"}     # it rolls
    return m, rec.values()


def test_the_force_of_a_slope_wall_on_a_rolling_disc():
    overlap = MASS * G * np.cos(THETA) / KN
    scene = {"time": {"dt": 1e-4, "end": 0.5}, "gravity": [0.0, -G], "materials": MATERIALS,
             "integrator": "trapezoidal", "contact": CONTACT,
             "walls": [{"name": "slope", "points": [list(-10 * UP), list(10 * UP)], "material": "s"}],
             "discs": [{"center": list((R - overlap) * NORMAL), "radius": R, "material": "s"}],
             "probes": [_mean("x", disc=0, component="x"),
                        _mean("y", disc=0, from_wall="slope", component="y"),
                        _mean("magnitude", disc=0, component="magnitude")]}
    _, v = _run(scene)
    scale = np.hypot(*EXPECTED)
    assert abs(v["x"] - EXPECTED[0]) <= 1e-3 * scale
    assert abs(v["y"] - EXPECTED[1]) <= 1e-3 * scale
    # the mean of |F| is at least |mean F| (the ringing): measured 0.36 % above
    assert scale * (1 - 1e-3) <= v["magnitude"] <= 1.01 * scale


def test_the_force_between_two_discs_is_equal_and_opposite():
    """The slope is the side of a held disc of radius 1e3 (locally a 20 degree slope; its
    curvature over the 0.5 m rolled changes the angle by 5e-4 rad): the probe on the ball
    (disc 0, the pair's first) and on the ground from the ball (disc 1, its second)."""
    big = 1e3
    overlap = MASS * G * np.cos(THETA) / KN
    ball = (R - overlap) * NORMAL
    scene = {"time": {"dt": 1e-4, "end": 0.5}, "gravity": [0.0, -G], "materials": MATERIALS,
             "integrator": "trapezoidal", "contact": CONTACT,
             "discs": [{"center": list(ball), "radius": R, "material": "s", "group": "ball"},
                       {"center": list(-big * NORMAL), "radius": big, "material": "s", "group": "ground"}],
             "prescribed_motion": [{"group": "ground", "velocity": [0.0, 0.0]}],
             "probes": [_mean("ball_x", group="ball", component="x"),
                        _mean("ball_y", group="ball", from_group="ground", component="y"),
                        _mean("ground_x", group="ground", from_group="ball", component="x"),
                        _mean("ground_y", group="ground", component="y")]}
    _, v = _run(scene)
    scale = np.hypot(*EXPECTED)
    assert abs(v["ball_x"] - EXPECTED[0]) <= 2e-3 * scale and abs(v["ball_y"] - EXPECTED[1]) <= 2e-3 * scale
    assert v["ground_x"] == pytest.approx(-v["ball_x"], rel=1e-12)
    assert v["ground_y"] == pytest.approx(-v["ball_y"], rel=1e-12)


@pytest.mark.parametrize("change,message", [
    ({"group": "rocks"}, r"probes\[0\]\.group: no disc in this group; got 'rocks'; allowed: one of the groups 'ball'"),
    ({"group": "ball", "from_wall": "floor"}, r"probes\[0\]\.from_wall: no wall of this name; got 'floor'; "
                                              r"allowed: none \(the scene has no walls\)"),
    ({"group": "ball", "disc": 0}, r"needs exactly one of 'group' or 'disc'"),
    ({"group": "ball", "from_group": "ball", "from_wall": "w"}, r"at most one of 'from_group' or 'from_wall'"),
    ({"group": "ball", "component": None}, r"kind 'contact_force' needs 'component'"),
    ({"group": ""}, r"probes\[0\]\.group: no disc in this group; got ''"),        # '' is no group
    ({"group": "ball", "from_group": "ball"}, r"the contacts within a group cancel"),
])
def test_bad_contact_force_probes_are_named(change, message):
    probe = {"name": "f", "kind": "contact_force", "component": "y", **change}
    probe = {k: v for k, v in probe.items() if v is not None}
    scene = {"time": {"dt": 1e-3, "steps": 1}, "materials": MATERIALS, "contact": CONTACT,
             "discs": [{"center": [0, 0], "radius": R, "material": "s", "group": "ball"}], "probes": [probe]}
    with pytest.raises(SceneError, match=message):
        Model.from_dict(scene)
    with pytest.raises(SceneError, match=r"'group' is not a key of kind 'disc' \(it would do nothing\)"):
        Model.from_dict(dict(scene, probes=[{"name": "f", "kind": "disc", "disc": 0, "field": "x", "group": "ball"}]))


def test_a_contact_force_probe_needs_contact_laws():
    scene = {"time": {"dt": 1e-3, "steps": 1}, "materials": MATERIALS,
             "discs": [{"center": [0, 0], "radius": R, "material": "s", "group": "ball"}],
             "probes": [{"name": "f", "kind": "contact_force", "group": "ball", "component": "y"}]}
    with pytest.raises(SceneError, match=r"probes\[0\]\.kind: a contact_force probe in a scene without contact laws"):
        Model.from_dict(scene)
