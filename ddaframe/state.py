"""Structure-of-arrays state of all discs.

Velocities are stored in the scaled form of the unknowns, V = (du, dv, l dphi, l deps)
per unit time, so that the integrator works on one (n, 4) array; the physical views
(velocity, angular_velocity, strain_rate) divide by l.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class DiscState:
    position: np.ndarray       # (n, 2) centre
    radius: np.ndarray         # (n,) natural radius
    rotation: np.ndarray       # (n,) phi, radians
    strain: np.ndarray         # (n,) uniform strain eps
    rate: np.ndarray           # (n, 4) scaled velocities V
    accel: np.ndarray          # (n, 4) scaled accelerations (used by Newmark beta != 1/2)
    density: np.ndarray        # (n,) M, mass per unit area
    young: np.ndarray          # (n,) E
    poisson: np.ndarray        # (n,) nu
    viscosity: np.ndarray      # (n,) eta
    length: float              # characteristic length l
    material: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    group: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype="<U1"))

    @property
    def count(self) -> int:
        return int(self.radius.shape[0])

    # physical views ------------------------------------------------------------
    @property
    def velocity(self) -> np.ndarray:
        return self.rate[:, :2]

    @property
    def angular_velocity(self) -> np.ndarray:
        return self.rate[:, 2] / self.length

    @property
    def strain_rate(self) -> np.ndarray:
        return self.rate[:, 3] / self.length

    @property
    def current_radius(self) -> np.ndarray:
        return self.radius * (1.0 + self.strain)

    @property
    def mass(self) -> np.ndarray:
        """(n,) M pi r^2 (read-only; see mass_diagonal)."""
        return self.mass_diagonal()[:, 0]

    @property
    def all_discs(self) -> np.ndarray:
        """(n, 1) entities 0..n-1 of the per-disc terms (one array, kept)."""
        cached = self.__dict__.get("_all_discs")
        if cached is None or cached.shape[0] != self.count:
            cached = np.arange(self.count)[:, None]
            cached.flags.writeable = False
            self.__dict__["_all_discs"] = cached
        return cached

    def mass_diagonal(self) -> np.ndarray:
        """(n, 4) diagonal of M*S, S = integral of T^T T dA (eq. 17). Computed once:
        radius, density and length do not change during a run (read-only result)."""
        key = (self.radius, self.density, self.length)
        cached = self.__dict__.get("_mass_diagonal")
        if cached is None or cached[0][0] is not key[0] or cached[0][1] is not key[1] or cached[0][2] != key[2]:
            r2 = self.radius**2
            s = np.empty((self.count, 4))
            s[:, 0] = s[:, 1] = np.pi * r2
            s[:, 2] = s[:, 3] = np.pi * r2 * r2 / (2.0 * self.length**2)
            s *= self.density[:, None]
            s.flags.writeable = False
            cached = (key, s)
            self.__dict__["_mass_diagonal"] = cached
        return cached[1]

    # attached points -------------------------------------------------------------
    def attached_offset(self, disc: np.ndarray, reference_offset: np.ndarray) -> np.ndarray:
        """Current offset of material points given their offset in the reference state.

        A point rotates with the disc and follows its uniform strain:
        offset = (1 + eps) R(phi) reference_offset.
        """
        return point_offsets(self.rotation, self.strain, disc, reference_offset)

    def reference_offset(self, disc: np.ndarray, point: np.ndarray) -> np.ndarray:
        """Inverse of attached_offset for points given in current coordinates."""
        off = point - self.position[disc]
        c, s = np.cos(self.rotation[disc]), np.sin(self.rotation[disc])
        scale = 1.0 + self.strain[disc]
        ox, oy = off[:, 0], off[:, 1]
        return np.stack([(c * ox + s * oy) / scale, (-s * ox + c * oy) / scale], axis=1)


def point_offsets(rotation, strain, disc: np.ndarray, reference_offset: np.ndarray) -> np.ndarray:
    """(k, 2) current offsets (1 + eps) R(phi) o of points at reference offsets o (k, 2) on
    discs ``disc`` of rotations phi and strains eps (``DiscState.attached_offset``)."""
    c, s = np.cos(rotation[disc]), np.sin(rotation[disc])
    scale = 1.0 + strain[disc]
    ox, oy = reference_offset[:, 0], reference_offset[:, 1]
    return np.stack([scale * (c * ox - s * oy), scale * (s * ox + c * oy)], axis=1)


def displacement_matrix(offset: np.ndarray, length: float, stretch: np.ndarray | None = None) -> np.ndarray:
    """T(x, y) of eq. (1) for points at ``offset`` = (x - x0, y - y0): shape (k, 2, 4).
    ``stretch`` (k,): 1 + eps of each point's disc, whose strain column is then
    offset / ((1 + eps) l): with the strain's additive update (eps += D4 / l) a point at
    p = c + (1 + eps) R(phi) p_hat moves by R(phi) p_hat D4 / l (docs/formulation.md §2.5);
    None: 1 (points of the natural disc)."""
    dx, dy = offset[:, 0] / length, offset[:, 1] / length
    k = offset.shape[0]
    t = np.zeros((k, 2, 4))
    t[:, 0, 0] = 1.0
    t[:, 1, 1] = 1.0
    t[:, 0, 2] = -dy
    t[:, 1, 2] = dx
    if stretch is not None:
        dx, dy = dx / stretch, dy / stretch
    t[:, 0, 3] = dx
    t[:, 1, 3] = dy
    return t


def rigid_increment(position: np.ndarray, length: float, translation, angle: float,
                    pivot=(0.0, 0.0)) -> np.ndarray:
    """Increments (n, 4) of an infinitesimal rigid motion of all discs (used by tests)."""
    rel = position - np.asarray(pivot, float)
    d = np.zeros((position.shape[0], 4))
    d[:, 0] = translation[0] - angle * rel[:, 1]
    d[:, 1] = translation[1] + angle * rel[:, 0]
    d[:, 2] = length * angle
    return d
