"""A ddaframe scene run by LAMMPS (GRANULAR package): the explicit-DEM side of the
time-to-solution benchmark (``solution.py``).

What is carried over from the resolved scene (a ``ddaframe.Model``): every disc's centre,
radius, mass (the scene's mass per unit thickness, m = rho pi r^2, set as LAMMPS's per-atom
mass) and velocity; gravity; the linear normal spring k_n (``hooke``, no damping unless
asked), the history tangential spring k_t and friction mu (``linear_history``: the
``cundall_strack`` law). The paper's ``shear_contact`` law, whose stick spring acts on the
step's shear displacement only (no history), has no LAMMPS counterpart: it is run with the
same ``linear_history`` spring, which matters in transients and not at rest (the
quasi-static ``settle`` case of ``solution.py`` uses it). Discs that carry fixed springs are frozen (not integrated, their mutual pairs
excluded): in the scene they are held by springs 50 to 100 times stiffer than the contacts.
Discs are rigid (``nve/sphere disc``, I = m r^2 / 2); a ddaframe scene that makes its discs
stiff by a large E instead (the shared stiff scenes) is the same physics to within the
strain the contacts give the discs. No rolling or twisting resistance.

Units: ``units si`` with the scene's numbers as given (t, m, s, kN): consistent, since
1 kN / 1 t = 1 N / 1 kg (``lammps_baseline.py``). One MPI rank, one thread.
"""
from __future__ import annotations

import numpy as np

try:
    from .lammps_baseline import _lammps
except ImportError:                     # pragma: no cover - script use
    from lammps_baseline import _lammps  # type: ignore[no-redef]

MOBILE, FROZEN = 1, 2                   # LAMMPS atom types


def frozen_mask(model) -> np.ndarray:
    """(n,) True for the discs that carry a fixed spring."""
    mask = np.zeros(model.state.count, dtype=bool)
    springs = model.scene.fixed_springs
    if springs is not None and springs.disc.size:
        mask[springs.disc] = True
    return mask


def frozen_model_sets(model) -> list[tuple[str, object]]:
    """The scene changes (``Model.from_yaml``'s ``sets``) that make ddaframe's scene the
    model LAMMPS runs of it: every material rigid (no strain unknown), the fixed springs
    removed and the discs that carried them held at rest by a prescribed motion (frozen)."""
    sets = [(f"materials.{name}.rigid", True) for name in model.scene.materials.names]
    frozen = np.flatnonzero(frozen_mask(model))
    if frozen.size:
        held = [{"discs": frozen.tolist(), "velocity": [0.0, 0.0]}]
        given = list(model.scene.raw.get("prescribed_motion") or [])
        sets += [("fixed_springs", None), ("prescribed_motion", given + held)]
    return sets


def explicit_limits(path, sets=()) -> dict:
    """The central-difference limits 2 / omega_max (``ddaframe.spectrum.critical_time_step``:
    the initial state linearised, every candidate pair closed with its linear springs, so
    every stick spring sticking) of the scene at ``path`` with ``sets``: ``scene``, as
    ddaframe runs it (its fixed springs and its discs' strains among the modes), and
    ``frozen``, of LAMMPS's model of it (``frozen_model_sets``), the limit of the contacts,
    and ``frozen_normal``, of that model's normal springs alone (the shear law left out)."""
    from ddaframe import Model, spectrum
    model = Model.from_yaml(path, list(sets))
    frozen = Model.from_yaml(path, list(sets) + frozen_model_sets(model))
    shear = model.scene.contact.shear
    return {"scene": spectrum.critical_time_step(model), "frozen": spectrum.critical_time_step(frozen),
            "frozen_normal": spectrum.critical_time_step(frozen, () if shear is None else (shear.law,))}


def contact_parameters(model) -> tuple[float, float, float]:
    """(k_n, k_t, mu) of the scene's linear contact laws (k_t = mu = 0 without a shear law)."""
    c = model.scene.contact
    if c.normal.law != "normal_contact":
        raise ValueError(f"contact.normal.law: {c.normal.law!r} has no LAMMPS counterpart here; "
                         "only the linear normal_contact")
    kn = float(c.normal.stiffness)
    if c.shear is None:
        return kn, 0.0, 0.0
    if c.shear.law not in ("cundall_strack", "shear_contact"):
        raise ValueError(f"contact.shear.law: {c.shear.law!r} has no LAMMPS counterpart here; "
                         "only cundall_strack and shear_contact")
    kt = float(c.shear.stiffness if c.shear.stiffness is not None else kn)
    return kn, kt, float(c.shear.friction)


def build(model, dt: float, *, normal_damping: float = 0.0, viscous: float = 0.0,
          neighbor: str = "multi"):
    """A LAMMPS instance holding ``model``'s scene at its current state, set up (``run 0``),
    with time step ``dt``. ``normal_damping``: the hooke damping coefficient (``damping
    velocity``: force per relative normal velocity); ``viscous``: a global ``fix viscous``
    coefficient (force per velocity) on the mobile discs. Returns (lmp, frozen mask)."""
    lammps = _lammps()
    s = model.state
    frozen = frozen_mask(model)
    kn, kt, mu = contact_parameters(model)
    r = np.asarray(s.radius, dtype=float)
    x = np.asarray(s.position, dtype=float)
    pad = 4.0 * r.max()
    lo, hi = x.min(axis=0) - pad, x.max(axis=0) + pad
    skin = 0.1 * float(r.min())
    lmp = lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    lmp.commands_list([
        "units si", "dimension 2", "atom_style sphere", "atom_modify map array",
        "boundary m m p", "comm_modify vel yes",
        f"region box block {lo[0]} {hi[0]} {lo[1]} {hi[1]} -0.5 0.5",
        "create_box 2 box",
    ])
    n = s.count
    xyz = np.zeros((n, 3))
    xyz[:, :2] = x
    types = np.where(frozen, FROZEN, MOBILE)
    lmp.create_atoms(n, list(range(1, n + 1)), types.tolist(), xyz.ravel().tolist())
    nlocal = lmp.extract_setting("nlocal")
    ids = np.asarray(lmp.numpy.extract_atom("id")[:nlocal]) - 1
    lmp.numpy.extract_atom("radius")[:nlocal] = r[ids]
    lmp.numpy.extract_atom("rmass")[:nlocal] = np.asarray(s.mass, dtype=float)[ids]
    v = lmp.numpy.extract_atom("v")
    v[:nlocal, :2] = np.asarray(s.rate, dtype=float)[ids, :2]
    length = np.broadcast_to(np.asarray(s.length, dtype=float), (n,))    # l: rate[:, 2] = l omega
    lmp.numpy.extract_atom("omega")[:nlocal, 2] = np.asarray(s.rate, dtype=float)[ids, 2] / length[ids]
    g = model.scene.gravity
    gnorm = 0.0 if g is None else float(np.hypot(g[0], g[1]))
    tangential = (f"tangential linear_history {kt} 0.0 {mu}" if kt > 0
                  else "tangential linear_nohistory 0.0 0.0")
    cmds = [
        "group mobile type 1", "group frozen type 2",
        "pair_style granular",
        f"pair_coeff * * hooke {kn} {normal_damping} damping velocity {tangential}",
    ]
    if neighbor == "multi":
        cmds += [f"neighbor {skin} multi", "neigh_modify delay 0 every 1 check yes"]
    else:
        cmds += [f"neighbor {skin} bin", "neigh_modify delay 0 every 1 check yes"]
    cmds += ["neigh_modify exclude type 2 2", "fix integrate mobile nve/sphere disc"]
    if gnorm > 0:
        cmds.append(f"fix gravity mobile gravity {gnorm} vector {g[0] / gnorm} {g[1] / gnorm} 0.0")
    if viscous > 0:
        cmds.append(f"fix viscous mobile viscous {viscous}")
    cmds += ["fix twod all enforce2d", f"timestep {dt}", "thermo_modify lost error",
             "thermo 1000000000", "run 0"]
    lmp.commands_list(cmds)
    return lmp, frozen


def per_disc(lmp, n: int, name: str) -> np.ndarray:
    """A per-atom array (``x``, ``v``, ``f``: their x and y; ``rmass``, ...) in the scene's
    disc order (LAMMPS keeps its atoms in its own order; atom id = disc index + 1)."""
    nlocal = lmp.extract_setting("nlocal")
    ids = np.asarray(lmp.numpy.extract_atom("id")[:nlocal]) - 1
    values = np.asarray(lmp.numpy.extract_atom(name)[:nlocal])
    if values.ndim == 2:
        values = values[:, :2]
    out = np.empty((n,) + values.shape[1:])
    out[ids] = values
    return out


def positions(lmp, n: int) -> np.ndarray:
    """(n, 2) the disc centres in the scene's order."""
    return per_disc(lmp, n, "x")


__all__ = ["build", "per_disc", "positions", "frozen_mask", "contact_parameters"]
