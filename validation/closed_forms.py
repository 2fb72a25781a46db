"""Closed-form references of the accuracy study (docs/accuracy.md).

* ``two_disc_collision``: head-on impact of two elastic discs with the linear contact
  spring kp. While the discs overlap the motion is linear in q = (u_i, u_j, eps_i, eps_j):
  overlap delta = a.q, a = (1, -1, r_i, r_j) (the contact follows each disc's uniform
  strain), energy kp/2 delta^2 + sum pi r^2 E/(1 - nu) eps^2, inertia diag(m_i, m_j,
  J_i, J_j) with m = rho pi r^2, J = rho pi r^4 / 2 (eq. 17). q(t) = expm(A t) q0 exactly;
  the contact ends at the first root of delta(t) after 0 (bracketed on a grid of T/2000,
  then Brent to 1e-15 s). Part of the kinetic energy stays in the discs' breathing, so the
  restitution is below 1 even without any damping.
* ``sliding_to_rolling``: a disc of radius r started sliding at v0 on a flat support with
  Coulomb friction mu (lever l = r - W/(2 kp) from the centre to the contact point, in
  the middle of the overlap): v_end = v0 q/(1 + q), q = 2 (l/r)^2, w_end = -v_end / l,
  rolling from t = v0 / (mu g (1 + q)).
"""
from __future__ import annotations

import numpy as np
from scipy.linalg import expm
from scipy.optimize import brentq


def two_disc_collision(r_i, r_j, rho_i, rho_j, e_i, e_j, nu_i, nu_j, kp, v_i, v_j):
    """(contact duration in s, restitution) of a head-on impact, disc i left of disc j,
    touching at t = 0 and approaching (v_i > v_j)."""
    a = np.array([1.0, -1.0, r_i, r_j])
    m = np.array([rho_i * np.pi * r_i**2, rho_j * np.pi * r_j**2,
                  rho_i * np.pi * r_i**4 / 2, rho_j * np.pi * r_j**4 / 2])
    k = kp * np.outer(a, a)
    k[2, 2] += 2 * np.pi * r_i**2 * e_i / (1 - nu_i)
    k[3, 3] += 2 * np.pi * r_j**2 * e_j / (1 - nu_j)
    big_a = np.zeros((8, 8))
    big_a[:4, 4:] = np.eye(4)
    big_a[4:, :4] = -k / m[:, None]
    y0 = np.concatenate([np.zeros(4), [v_i, v_j, 0.0, 0.0]])

    def state(t):
        return expm(big_a * t) @ y0

    def overlap(t):
        return float(a @ state(t)[:4])

    m_eff = m[0] * m[1] / (m[0] + m[1])
    t_rigid = np.pi * np.sqrt(m_eff / kp)          # the rigid-disc duration, a scale
    grid = np.linspace(t_rigid / 2000, 4 * t_rigid, 8000)
    step = expm(big_a * (grid[1] - grid[0]))
    y = state(grid[0])
    prev = float(a @ y[:4])
    for k_t in range(1, grid.size):               # closed-form set-up, not a time step
        y = step @ y
        cur = float(a @ y[:4])
        if prev > 0 >= cur:
            t_end = brentq(overlap, grid[k_t - 1], grid[k_t], xtol=1e-15)
            v = state(t_end)[4:6]
            return t_end, -(v[1] - v[0]) / (v_j - v_i)
        prev = cur
    raise ValueError("the discs do not separate within 4 rigid contact times")


def sliding_to_rolling(r, rho, kp, mu, g, v0):
    """(v_end, angular velocity at the end, time rolling starts) of a sliding disc."""
    w = rho * np.pi * r * r * g
    lever = r - w / (2 * kp)
    q = 2 * (lever / r) ** 2
    v_end = v0 * q / (1 + q)
    return v_end, -v_end / lever, v0 / (mu * g * (1 + q))


if __name__ == "__main__":
    print("two_disc_collision (scene two_disc_collision.yaml):",
          two_disc_collision(0.5, 0.5, 2.0, 2.0, 1e4, 1e4, 0.3, 0.3, 1e4, 1.0, 0.0))
