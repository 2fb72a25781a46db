"""Walls: disc-wall contacts through the contact stage and the laws, against closed forms.

A wall segment is a flat rigid body (ddaframe/contact/walls.py): the contact frame of a disc
and a segment is that of two discs whose second is flat, so every law applies unchanged.

Why the tolerances are tight: shi's update D = dt V0 + dt^2/2 a, V1 = 2 D / dt - V0 is exact
for a constant acceleration, and a disc on a straight wall under gravity has one, once the
contact springs' start-up transient has passed. Started in its equilibrium overlap, a disc
measured 1e-13 (rolling) to 2e-9 (sliding, the tangential spring's transient) relative
error in its acceleration at dt = 1e-4 (fit over the second half of 0.2 s); the tests allow
1e-6. The scenes are those of ``python -m ddaframe_validation.walls`` (docs/walls.md).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from ddaframe_validation.walls import (
    WEIGHT,
    R,
    disc,
    incline,
    lever_corrected,
    moving_floor,
    scene,
    wall_end_bounce,
)

from ddaframe import Model
from ddaframe.errors import HealthStop, SceneError
from ddaframe.scene.build import build_scene

# ------------------------------------------------------------------ resting, inclines


def test_disc_resting_on_a_wall_overlaps_by_its_weight_over_kn():
    kn = 1e7
    delta = WEIGHT / kn
    # started in its equilibrium overlap: it stays there (round-off: 1e-12 of delta)
    m = Model.from_dict(scene([disc((0.0, R - delta))], [{"points": [[-2, 0], [2, 0]], "material": "steel"}],
                              kn=kn, steps=200)).run()
    assert R - m.state.position[0, 1] == pytest.approx(delta, rel=1e-9)
    c = m.contacts
    assert c.pairs.tolist() == [[0, -1]] and c.wall.tolist() == [0]
    assert c.normal_force[0] == pytest.approx(WEIGHT, rel=1e-9)
    assert c.wall_point[0] == pytest.approx([0.0, 0.0], abs=1e-12)
    # started touching, quasi-static (each step from rest): it settles into the same overlap
    q = Model.from_dict(scene([disc((0.0, R))], [{"points": [[-2, 0], [2, 0]], "material": "steel"}],
                              kn=kn, steps=50, dt=1e-2, integrator={"name": "shi", "dynamics": 0.0})).run()
    assert R - q.state.position[0, 1] == pytest.approx(delta, rel=1e-9)


@pytest.mark.parametrize("law", ["cundall_strack", "coulomb_friction"])
@pytest.mark.parametrize("theta, friction", [(20, 0.5), (55, 0.5), (60, 0.5), (70, 0.3)])
def test_disc_rolls_at_two_thirds_g_sin_or_slides_at_g_sin_minus_mu_cos(law, theta, friction):
    # 55 and 60 degrees straddle the rolling limit tan = 3 mu (56.3 degrees for mu = 0.5)
    a, state, delta = incline(theta, friction, law)
    rolling, sliding, rolls = lever_corrected(theta, friction, delta)
    assert a == pytest.approx(rolling if rolls else sliding, rel=1e-6)
    assert state == ("stick" if rolls else "slip")


# ------------------------------------------------------------------- ends and corners


def test_a_convex_vertex_is_one_contact_and_a_concave_corner_two():
    kn = 1e7
    delta = WEIGHT / kn
    # the apex of a roof (two segments meeting at (0, 0)); the disc rests on the vertex: one
    # contact (normal vertical), overlap W / kn; two would halve it
    roof = {"points": [[-2, -1], [0, 0], [2, -1]], "material": "steel"}
    m = Model.from_dict(scene([disc((0.0, R - delta))], [roof], kn=kn, steps=200)).run()
    closed = m.contacts.state != "open"
    assert int(closed.sum()) == 1
    assert R - m.state.position[0, 1] == pytest.approx(delta, rel=1e-9)
    # a free wall end (a horizontal segment ending under the centre) is a vertex too
    ledge = {"points": [[-2, 0], [0, 0]], "material": "steel"}
    e = Model.from_dict(scene([disc((0.0, R - delta))], [ledge], kn=kn, steps=1)).run()
    assert e.contacts.normal_force[0] == pytest.approx(WEIGHT, rel=1e-9)
    # a symmetric valley of half-angle alpha from the vertical: two contacts, each normal
    # force W / (2 sin alpha) (the normals make alpha' = 90 - alpha with the vertical)
    alpha = math.radians(60.0)
    side = [math.sin(alpha), math.cos(alpha)]
    valley = {"points": [[-2 * side[0], 2 * side[1]], [0, 0], [2 * side[0], 2 * side[1]]], "material": "steel"}
    fn = WEIGHT / (2.0 * math.sin(alpha))
    height = (R - fn / kn) / math.sin(alpha)
    v = Model.from_dict(scene([disc((0.0, height))], [valley], kn=kn, steps=200)).run()
    closed = v.contacts.state != "open"
    assert int(closed.sum()) == 2
    assert v.contacts.normal_force[closed] == pytest.approx([fn, fn], rel=1e-9)


@pytest.mark.parametrize("integrator", ["shi", "trapezoidal"])
def test_a_disc_hitting_a_wall_end_head_on_bounces_back_along_the_wall(integrator):
    # a horizontal segment ending at x = 0; the disc at its height moving in -x at 1 m/s,
    # no gravity: the contact normal is the x axis and the rigid disc on the linear spring
    # rebounds with the restitution of the integrator's oscillator (wall_end_bounce: 1 for
    # trapezoidal, 0.9392 for shi); the contact opening and closing between steps add
    # O(dt) (measured: 0.9400 for shi, 1.0008 for trapezoidal; at dt / 2 0.9693 against
    # 0.9692 and 1.00015), hence 2e-3
    e, speed = wall_end_bounce(integrator)
    assert speed == pytest.approx(e, abs=2e-3)


@pytest.mark.parametrize("speed", [100.0])
def test_a_wall_is_never_tunnelled(speed):
    # a small disc at 100 m/s against a wall, dt 1e-3: it moves two radii per step. With the
    # default health monitors it either bounces or stops at a health check; it never ends
    # up behind the wall
    r = 0.05
    wall = {"points": [[0.0, -1.0], [0.0, 1.0]], "material": "steel"}
    sc = scene([disc((-(r + 0.15), 0.0), velocity=(speed, 0.0), radius=r)], [wall], kn=1e6, dt=1e-3,
               steps=50, gravity=[0.0, 0.0])
    sc.pop("health")
    m = Model.from_dict(sc)
    try:
        for _ in range(50):
            m.step()
            assert m.state.position[0, 0] < 0.0
    except HealthStop:
        assert m.state.position[0, 0] < 0.0
    else:
        assert m.state.velocity[0, 0] < 0.0           # it bounced


# ----------------------------------------------------------------- motion and state


def test_a_disc_on_an_accelerating_floor_rolls_at_a_third_of_its_acceleration():
    # the floor accelerates at a = 10 m/s^2 for 0.1 s, then moves at 1 m/s: rolling without
    # slip about the contact point at the arm l = r - delta/2 (I = m r^2 / 2) the centre gains
    # v = a t I / (I + m l^2) (a t / 3 for l = r) and the spin (v_floor - v) / l. Measured
    # 7.8e-11 relative (the tangential spring's transient; 1.9e-9 after 3 s): tolerance 1e-8
    m = Model.from_dict(moving_floor(300)).run()
    arm = R - 0.5 * WEIGHT / 1e6
    v = 0.5 * R * R / (0.5 * R * R + arm * arm)
    assert m.state.velocity[0, 0] == pytest.approx(v, rel=1e-8)
    assert m.state.angular_velocity[0] == pytest.approx((1.0 - v) / arm, rel=1e-8)
    assert m.energy()["work"] > 0.0                     # the moving wall did work on the disc


def test_state_dict_round_trip_with_a_moving_wall_is_bitwise():
    a = Model.from_dict(moving_floor()).step(120)
    saved = a.state_dict()
    a.step(120)
    b = Model.from_dict(moving_floor())
    b.load_state_dict(saved)
    b.step(120)
    assert np.array_equal(a.state.position, b.state.position)
    assert np.array_equal(a.state.rate, b.state.rate)
    assert np.array_equal(a.contacts.shear_force, b.contacts.shear_force)
    assert a.energy() == b.energy()


def test_checkpoint_with_walls_restores_bitwise(tmp_path):
    from ddaframe import checkpoint
    a = Model.from_dict(moving_floor()).step(120)
    checkpoint.save(a, tmp_path)
    a.step(120)
    meta, arrays = checkpoint.latest(tmp_path)
    b = Model.from_dict(meta["scene"])
    checkpoint.restore(b, meta, arrays)
    b.step(120)
    assert np.array_equal(a.state.position, b.state.position)
    assert np.array_equal(a.state.rate, b.state.rate)
    assert a.energy() == b.energy()


# ----------------------------------------------------------------------- input errors


@pytest.mark.parametrize("change, field", [
    (lambda s: s["walls"][0].update(material="lead"), "walls[0].material"),
    (lambda s: s["walls"][0].update(points=[[0, 0], [0, 0]]), "walls[0]"),
    (lambda s: s["walls"][0].update(points=[[0, 0], [1, 0]], closed=True), "walls[0]"),
    (lambda s: s["walls"][0].update(points=[[0, 0]]), "walls[0].points"),
    (lambda s: s["walls"][0].update(motion={"velocity": [1, 0], "displacement": [0, 0]}), "walls[0].motion"),
    (lambda s: s["walls"][0].update(motion={"velocity": [{"sine": {"amplitude": 1}}, 0]}), "walls[0].motion"),
    (lambda s: s.update(prescribed_motion=[{"disc": 5, "velocity": [1, 0]}]), "prescribed_motion[0].disc"),
    (lambda s: s.update(prescribed_motion=[{"group": "x", "velocity": [1, 0]}]), "prescribed_motion[0].group"),
    (lambda s: s["materials"]["rock"].update(rigid="yes"), "materials.rock.rigid"),
    (lambda s: s.update(integrator={"name": "shi", "dynamics": 1.5}), "integrator.dynamics"),
])
def test_bad_wall_and_motion_input_is_one_line_naming_the_field(change, field):
    s = scene([disc((0.0, R))], [{"points": [[-2, 0], [2, 0]], "material": "steel"}])
    change(s)
    with pytest.raises(SceneError) as err:
        build_scene(s)
    text = str(err.value)
    assert "\n" not in text and field in text, text


def test_walls_need_contact_laws():
    s = scene([disc((0.0, R))], [{"points": [[-2, 0], [2, 0]], "material": "steel"}])
    s.pop("contact")
    with pytest.raises(SceneError, match="walls: a scene with walls needs contact laws"):
        Model.from_dict(s)


def test_a_disc_starting_inside_a_wall_is_refused():
    s = scene([disc((0.0, 0.3))], [{"points": [[-2, 0], [2, 0]], "material": "steel"}])
    with pytest.raises(SceneError, match="disc 0 overlaps wall segment 0"):
        Model.from_dict(s)


def test_a_contact_without_a_normal_is_refused_whatever_the_overlap_limit():
    """A disc centred on a wall, or two discs with one centre, have no contact normal
    (0 / 0): with health.max_initial_overlap null the run stopped at step 1 with 'energy grew
    by nan'; it is refused at the build, naming the pair."""
    s = scene([disc((0.0, 0.0))], [{"points": [[-2, 0], [2, 0]], "material": "steel"}])
    s["health"] = {"max_initial_overlap": None}
    with pytest.raises(SceneError, match="disc 0 has its centre on wall segment 0: .*no normal"):
        Model.from_dict(s)
    s = scene([disc((0.0, 1.0)), disc((0.0, 1.0))], [{"points": [[-2, 0], [2, 0]], "material": "steel"}])
    s["health"] = {"max_initial_overlap": None}
    with pytest.raises(SceneError, match="discs 0 and 1 have the same centre: .*no normal"):
        Model.from_dict(s)


def test_many_discs_at_one_point_are_refused_before_their_pairs_are_made():
    """3,000 discs at one point made 4.5 million candidate pairs before the same-centre check
    (100,000: a MemoryError traceback); they are refused from a sort of the centres."""
    s = scene([disc((0.0, 1.0)) for _ in range(3000)], [{"points": [[-2, 0], [2, 0]], "material": "steel"}])
    s["health"] = {"max_initial_overlap": None}
    with pytest.raises(SceneError, match=r"discs 0 and 1 have the same centre, and 2998 more: .*no normal"):
        Model.from_dict(s)


def test_a_fast_walls_own_travel_is_searched():
    """A plate moving at 20 m/s (2 cm a step) towards a disc 0.258 m away: the search
    margin held the discs' travel only, so the plate passed 2 mm into the disc within a
    step unlisted and met it 1.9 cm deep the next (the disc left at 40.89 m/s). With the
    walls' travel in their search the run is the one whose search distance (0.1 m) covers
    every step: 39.754 m/s."""
    scene = {"time": {"dt": 1e-3, "steps": 80},
             "materials": {"rock": {"density": 2.0, "young": 1e9, "poisson": 0.3, "rigid": True},
                           "steel": {"density": 7.8, "young": 2e8, "poisson": 0.3}},
             "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "rock"}],
             "walls": [{"name": "plate", "points": [[-0.758, -2.0], [-0.758, 2.0]], "material": "steel",
                        "motion": {"velocity": [20.0, 0.0]}}],
             "contact": {"normal": {"stiffness": 1e6}}, "integrator": "trapezoidal",
             "health": {"max_penetration_ratio": None}}
    default = Model.from_dict(scene).run()
    scene["contact"]["detection"] = {"search_distance": 0.1}
    covered = Model.from_dict(scene).run()
    assert default.state.rate[0, 0] == pytest.approx(covered.state.rate[0, 0], rel=1e-12)
    assert covered.state.rate[0, 0] == pytest.approx(39.754, abs=1e-3)


_W = 2.0 * np.pi * 0.25 * 9.81            # weight of a rigid disc r 0.5, density 2 (kN)


def _resting(walls: list, kn: float = 1e7, steps: int = 300) -> Model:
    """A rigid disc at x = 0 at its static overlap W / kn above y = 0, on ``walls``,
    quasi-static (dynamics 0), frictionless."""
    return Model.from_dict({
        "time": {"dt": 1e-3, "steps": steps}, "gravity": [0.0, -9.81],
        "materials": {"rock": {"density": 2.0, "young": 1e9, "poisson": 0.3, "rigid": True},
                      "steel": {"density": 7.8, "young": 2e8, "poisson": 0.3}},
        "discs": [{"center": [0.0, 0.5 - _W / kn], "radius": 0.5, "material": "rock"}],
        "walls": [{"name": f"w{k}", "points": pts, "material": "steel"} for k, pts in enumerate(walls)],
        "contact": {"normal": {"stiffness": kn}}, "integrator": {"name": "shi", "dynamics": 0.0},
        "solver": "direct"}).run()


@pytest.mark.parametrize("case, walls", [
    ("one polyline", [[[-2, 0], [0, 0], [2, 0]]]),
    ("two walls meeting at the disc", [[[-2, 0], [0, 0]], [[0, 0], [2, 0]]]),
    ("two walls, one reversed", [[[-2, 0], [0, 0]], [[2, 0], [0, 0]]]),
    ("a wall ending on another (a T)", [[[-2, 0], [2, 0]], [[0, -1], [0, 0]]]),
    ("a floor of 1 cm segments", [[[-2 + 0.01 * k, 0.0] for k in range(401)]]),
])
def test_a_vertex_counts_once_and_only_where_it_is_the_nearest_point(case, walls):
    """The disc rests on one contact carrying its weight W at the overlap W / kn, however the
    ground is cut. A vertex shared by two walls, or a wall's end on another wall, counted
    once for each (two contacts of W / 2: 7.70 kN each); and a short segment kept its vertex
    contact when its neighbour's nearest point was its far end (a floor of 1 cm segments at
    kn 1e5: two contacts holding 0.83 of the overlap). A vertex contact is now dropped when
    another candidate segment through the vertex has its nearest point elsewhere, and a
    vertex held by two is kept once."""
    kn = 1e5 if "1 cm" in case else 1e7
    m = _resting(walls, kn)
    c = m.contacts
    closed = c.state != "open"
    assert np.count_nonzero(closed) == 1, (case, c.normal_force)
    assert c.normal_force[closed][0] == pytest.approx(_W, rel=1e-9)
    assert m.state.position[0, 1] == pytest.approx(0.5 - _W / kn, rel=1e-12)
