"""ddaframe/spectrum.py on scenes that prescribe unknowns (rigid discs' strains, discs with
a prescribed motion): the step matrix is of the unknowns the solver finds, and the
frequencies and the mass condition are of those unknowns too."""
from __future__ import annotations

import math

import numpy as np
import pytest

from ddaframe import Model, spectrum

K, RHO, R = 1e6, 2.0, 0.5


def two_discs_on_springs(rigid: bool, held: bool) -> dict:
    """Two far-apart discs, each tied at its centre by a fixed spring K (no contact);
    ``held``: the second follows a prescribed motion (at rest)."""
    scene = {"time": {"dt": 1e-3, "steps": 1},
             "materials": {"rock": {"density": RHO, "young": 1e5, "poisson": 0.3, "rigid": rigid}},
             "discs": [{"center": [0.0, 0.0], "radius": R, "material": "rock"},
                       {"center": [10.0, 0.0], "radius": R, "material": "rock"}],
             "fixed_springs": [{"discs": [0, 1], "stiffness": K}]}
    if held:
        scene["prescribed_motion"] = [{"disc": 1, "velocity": [0.0, 0.0]}]
    return scene


@pytest.mark.parametrize("held", [False, True])
def test_a_rigid_disc_on_a_spring_has_the_frequency_sqrt_k_over_m(held):
    # a spring at the centre moves the translation only: the rigid disc's modes are
    # sqrt(K/m) (twice, or once per free disc) and 0 (its rotation); exact up to the
    # dense eigensolver's round-off (a few ulp of the largest eigenvalue K/m)
    m = Model.from_dict(two_discs_on_springs(rigid=True, held=held))
    mass = float(m.state.mass_diagonal()[0, 0])
    assert spectrum.max_frequency(m) == pytest.approx(math.sqrt(K / mass), rel=1e-12)
    # the matrix is of the free unknowns: per disc u, v, phi (no strain), less the held
    # disc's translation and rotation
    size = 3 if held else 6
    assert spectrum.step_matrix(m).shape == (size, size)
    assert spectrum.free_unknowns(m).tolist() == ([0, 1, 2] if held else [0, 1, 2, 4, 5, 6])
    # the diagonal mass of those unknowns: m and the rotation's entry
    entries = m.state.mass_diagonal().reshape(-1)[spectrum.free_unknowns(m)]
    assert spectrum.mass_condition(m) == entries.max() / entries.min()
    assert spectrum.critical_time_step(m) == pytest.approx(2.0 / math.sqrt(K / mass), rel=1e-12)


def test_the_elastic_discs_strain_mode_is_in_the_spectrum_and_a_rigid_one_is_not():
    # the same discs elastic: four unknowns each, the strain's mode above the spring's
    # for this soft spring; made rigid, the strain is not an unknown and the spring's
    # frequency is the largest
    elastic = Model.from_dict(two_discs_on_springs(rigid=False, held=False))
    rigid = Model.from_dict(two_discs_on_springs(rigid=True, held=False))
    assert spectrum.step_matrix(elastic).shape == (8, 8)
    assert np.array_equal(spectrum.free_unknowns(elastic), np.arange(8))
    assert spectrum.max_frequency(elastic) > spectrum.max_frequency(rigid)
