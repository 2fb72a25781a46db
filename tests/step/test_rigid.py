"""Rigid discs (``materials.<name>.rigid``): no strain unknown and no elastic term.

The closed form: a column of k discs at rest on a floor wall, linear normal springs kn.
The normal force of contact q (counted from the top, q = 1 .. k, k the floor) is q W. An
elastic disc's uniform strain answers the normal forces on it (the strain row of E is
r / l): K44 (l eps) = -(sum of its contact forces) r / l with K44 = 2 pi r^2 E / ((1 - nu) l^2),
so its radius shrinks by dr_q = (F_above + F_below) (1 - nu) / (2 pi E) = (2q - 1) W (1 - nu) /
(2 pi E). The top disc's centre then sits lower than the rigid column's by
dr_1 + 2 (dr_2 + ... + dr_k): exact for the quadratic energy of the static state, and
-> 0 as 1 / E, so rigid discs are the limit of a large Young's modulus.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from ddaframe import Model
from ddaframe.errors import SceneError
from ddaframe.scene.build import build_scene

G, R, RHO, KN, NU = 9.81, 0.5, 2.0, 1e6, 0.3
WEIGHT = RHO * math.pi * R * R * G


def column(k=4, rigid=True, young=1e7, steps=60):
    """A quasi-static column of k discs on a floor, each started at its rigid equilibrium."""
    height, discs = 0.0, []
    for q in range(k, 0, -1):            # from the floor up: the contact below carries q W
        height += (R - q * WEIGHT / KN) if q == k else (2.0 * R - q * WEIGHT / KN)
        discs.append({"center": [0.0, height], "radius": R, "material": "rock"})
    return {"time": {"dt": 1e-2, "steps": steps}, "gravity": [0.0, -G],
            "materials": {"rock": {"density": RHO, "young": young, "poisson": NU, "rigid": rigid},
                          "floor": {"density": 1.0, "young": 1e9, "poisson": 0.3}},
            "discs": discs, "walls": [{"points": [[-2, 0], [2, 0]], "material": "floor"}],
            "contact": {"normal": {"stiffness": KN}},
            "integrator": {"name": "shi", "dynamics": 0.0}, "health": {"max_energy_growth": None}}


def test_the_rigid_column_carries_q_w_and_elastic_columns_tend_to_it_as_one_over_e():
    k = 4
    rigid = Model.from_dict(column(k)).run()
    closed = rigid.contacts.state != "open"
    forces = np.sort(rigid.contacts.normal_force[closed])
    assert forces == pytest.approx(WEIGHT * np.arange(1, k + 1), rel=1e-9)
    assert np.all(rigid.state.strain == 0.0)
    top = rigid.state.position[-1, 1]
    for young in (1e6, 1e7, 1e8):
        elastic = Model.from_dict(column(k, rigid=False, young=young, steps=200)).run()
        shrink = [(2 * q - 1) * WEIGHT * (1.0 - NU) / (2.0 * math.pi * young) for q in range(1, k + 1)]
        expected = shrink[0] + 2.0 * sum(shrink[1:])
        # the quasi-static iteration converges geometrically; 200 steps leave < 1e-9 of it
        assert top - elastic.state.position[-1, 1] == pytest.approx(expected, rel=1e-6)


def test_an_all_rigid_scene_solves_three_unknowns_per_disc():
    m = Model.from_dict(column(4, steps=3))
    sizes = []
    solve = m.solver.solve

    def spy(system, b, x0=None):
        sizes.append(b.size)
        return solve(system, b, x0)

    m.solver.solve = spy
    m.run()
    assert set(sizes) == {3 * 4}
    assert m.term("elastic") is None                    # no elastic term at all


def test_in_a_mixed_scene_the_elastic_term_acts_on_the_elastic_discs_only():
    s = column(3)
    s["materials"]["soft"] = {"density": RHO, "young": 1e7, "poisson": NU}
    s["discs"][1]["material"] = "soft"
    m = Model.from_dict(s).run()
    assert m.term("elastic").entities(m.context()).ravel().tolist() == [1]
    assert m.state.strain[0] == 0.0 and m.state.strain[2] == 0.0 and m.state.strain[1] < 0.0


def test_a_rigid_disc_with_an_initial_strain_is_refused():
    s = column(2)
    s["discs"][0]["strain"] = 0.01
    with pytest.raises(SceneError) as err:
        build_scene(s)
    assert "rigid material 'rock'" in str(err.value) and "\n" not in str(err.value)
