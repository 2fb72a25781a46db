"""An explicit-DEM baseline for the benchmark: LAMMPS (GRANULAR package) on the same scene.

The geometry is that of ``rockfall_scene(discs)`` in ``scene.py`` (same ``bed_shape``, so the
same disc count): a square-lattice sand bed (r = 0.05 m, area density 1.8), a fixed lining
row below, fixed side columns, and the rock (r = 0.3 m, area density 2.0) at 10 m/s downward
touching the top; gravity 9.8 m/s^2 downward, friction 0.5, normal and tangential contact
springs 1e4, dt = 1e-4 s.

Units: ``units si`` with the scene's numbers given as they are (t, m, s, kN). This is
consistent because 1 kN / 1 t = 1 N / 1 kg = 1 m/s^2: masses and forces are both read 1000x
too small, so the accelerations and hence the trajectories are the same. Masses are set with
``set ... density/disc`` (mass per area, m = rho pi r^2, as the scene's per unit thickness;
plain ``density`` would give sphere masses even in 2d).

Contact: ``pair_style granular`` with ``hooke`` normal (F_n = k_n * overlap, k_n = 1e4 force
per length, damping coefficient 0) plus ``damping velocity`` (so the damping is exactly zero:
no damping at all), tangential ``linear_history`` (k_t = 1e4, x_gamma_t = 0, mu = 0.5), no
rolling or twisting resistance. Discs are integrated by ``fix nve/sphere disc`` (moment of
inertia m r^2 / 2) on the mobile group only (sand bed and rock); the lining and the side
columns are type-separated, never integrated (rigidly fixed; in our scene they are held by
stiff springs instead), and their mutual pairs are excluded from the neighbour list.
``fix enforce2d`` on all. Neighbour list ``bin`` with skin 0.005 m,
``neigh_modify delay 0 every 1 check yes``; as the cut-off is set by the largest pair
(rock + disc), the bins are sized for the rock (``--neighbor multi`` gives the size-aware
list instead). One MPI rank, OMP_NUM_THREADS=1.

Timing, as in ``worker.py``: each repeat builds a fresh LAMMPS instance, does ``run 0`` for
the set-up (untimed), then times ``run STEPS pre no post no`` with ``time.perf_counter``;
the median repeat is reported.

    python validation/bench/lammps_baseline.py --sizes 4000,40000 --steps 200 --json out.json

Needs the ``lammps`` wheel (``pip install "lammps[mpi]"`` or ``pip install lammps``).
"""
from __future__ import annotations

import argparse
import ctypes
import glob
import json
import math
import os
import statistics
import sys
from time import perf_counter

os.environ.setdefault("OMP_NUM_THREADS", "1")

try:                                    # run as a module of the package or as a script
    from .scene import RADIUS, ROCK_RADIUS, bed_shape
except ImportError:                     # pragma: no cover - script use
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from scene import RADIUS, ROCK_RADIUS, bed_shape  # type: ignore[no-redef]

DT = 1.0e-4
GRAVITY = 9.8
K_NORMAL = 1.0e4
K_SHEAR = 1.0e4
FRICTION = 0.5
SKIN = 0.005
DENSITY = {"sand": 1.8, "rock": 2.0, "lining": 2.5}
SAND, LINING, WALL, ROCK = 1, 2, 3, 4          # LAMMPS atom types


def _preload_mpi() -> None:
    """The ``lammps[mpi]`` wheel links ``libmpi.so.12`` from the ``mpich`` wheel, which pip
    puts in ``<prefix>/lib`` (not on the loader path): load it globally before ``lammps``."""
    for prefix in {sys.prefix, sys.base_prefix, sys.exec_prefix}:
        for lib in sorted(glob.glob(os.path.join(prefix, "lib", "libmpi.so.12*"))):
            try:
                ctypes.CDLL(lib, mode=ctypes.RTLD_GLOBAL)
                return
            except OSError:
                pass


def _lammps():
    try:
        import lammps
    except ImportError as e:            # pragma: no cover
        raise SystemExit(f"the lammps Python module is not installed: {e}") from e
    try:
        lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"]).close()
    except OSError:
        _preload_mpi()
    return lammps


def geometry(discs: int) -> list[tuple[int, float, float, float]]:
    """(type, x, y, radius) of every disc, in the order and places of ``rockfall_scene``."""
    columns, rows = bed_shape(discs)
    s = 2.0 * RADIUS
    width = columns * s
    top = rows * s
    out = [(LINING, -s + i * s, 0.0, RADIUS) for i in range(columns + 2)]
    out += [(WALL, -s, s + j * s, RADIUS) for j in range(rows)]
    out += [(WALL, width, s + j * s, RADIUS) for j in range(rows)]
    out += [(SAND, i * s, s + j * s, RADIUS) for j in range(rows) for i in range(columns)]
    out.append((ROCK, (columns // 2) * s, top + RADIUS + ROCK_RADIUS, ROCK_RADIUS))
    return out


def build(lammps, discs: int, neighbor: str = "bin"):
    """A LAMMPS instance holding the scene, set up but not yet run."""
    atoms = geometry(discs)
    columns, rows = bed_shape(discs)
    s = 2.0 * RADIUS
    xlo, xhi = -s - 4 * RADIUS, columns * s + 4 * RADIUS
    ylo, yhi = -4 * RADIUS, rows * s + 2 * RADIUS + 4 * ROCK_RADIUS
    lmp = lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    lmp.commands_list([
        "units si",
        "dimension 2",
        "atom_style sphere",
        "atom_modify map array",
        "boundary m m p",                      # shrink-wrapped in x, y: nothing can leave
        "comm_modify vel yes",
        f"region box block {xlo} {xhi} {ylo} {yhi} -0.5 0.5",
        "create_box 4 box",
    ])
    n = len(atoms)
    ids = list(range(1, n + 1))
    types = [a[0] for a in atoms]
    x = []
    for a in atoms:
        x += [a[1], a[2], 0.0]
    lmp.create_atoms(n, ids, types, x)
    sand_d, rock_d = 2 * RADIUS, 2 * ROCK_RADIUS
    cmds = [
        f"set type {SAND} diameter {sand_d}", f"set type {SAND} density/disc {DENSITY['sand']}",
        f"set type {WALL} diameter {sand_d}", f"set type {WALL} density/disc {DENSITY['sand']}",
        f"set type {LINING} diameter {sand_d}", f"set type {LINING} density/disc {DENSITY['lining']}",
        f"set type {ROCK} diameter {rock_d}", f"set type {ROCK} density/disc {DENSITY['rock']}",
        f"group mobile type {SAND} {ROCK}",
        f"group fixed type {LINING} {WALL}",
        f"group rock type {ROCK}",
        "velocity all set 0.0 0.0 0.0",
        "velocity rock set 0.0 -10.0 0.0",
        "pair_style granular",
        (f"pair_coeff * * hooke {K_NORMAL} 0.0 damping velocity "
         f"tangential linear_history {K_SHEAR} 0.0 {FRICTION}"),
    ]
    if neighbor == "multi":
        cmds += [f"neighbor {SKIN} multi", "neigh_modify delay 0 every 1 check yes "
                 f"collection/type 2 {SAND},{LINING},{WALL} {ROCK}"]
    else:
        cmds += [f"neighbor {SKIN} bin", "neigh_modify delay 0 every 1 check yes"]
    cmds += [
        "neigh_modify exclude group fixed fixed",
        "fix integrate mobile nve/sphere disc",
        f"fix gravity mobile gravity {GRAVITY} vector 0.0 -1.0 0.0",
        "fix twod all enforce2d",
        f"timestep {DT}",
        "variable rvy equal vy[%d]" % n,
        "variable rvx equal vx[%d]" % n,
        "compute ke all ke",
        "thermo_style custom step atoms c_ke v_rvy",
        "thermo_modify lost error",
        "thermo 1000000000",
        "run 0",
    ]
    lmp.commands_list(cmds)
    return lmp


def measure(discs: int, steps: int = 200, repeats: int = 3, neighbor: str = "bin") -> dict:
    """Explicit-DEM speed of LAMMPS on the benchmark scene of about ``discs`` discs.

    ``units si`` with the scene's numbers as given (t, m, s, kN, which is consistent);
    ``pair_style granular``: ``hooke`` k_n = 1e4 with zero damping (``damping velocity``,
    coefficient 0: no damping), ``linear_history`` k_t = 1e4, mu = 0.5; fixed lining and side
    columns not integrated; ``neighbor 0.005 bin`` (or ``multi``), ``delay 0 every 1 check
    yes``; one rank, one thread. Each repeat: fresh instance, ``run 0`` (untimed), then
    ``run steps pre no post no`` timed; the median is returned with a sanity check of the
    state after the run.
    """
    lammps = _lammps()
    walls, checks = [], []
    version = None
    for _ in range(repeats):
        lmp = build(lammps, discs, neighbor)
        version = lmp.version()
        natoms = lmp.get_natoms()
        t0 = perf_counter()
        lmp.command(f"run {steps} pre no post no")
        walls.append(perf_counter() - t0)
        after = lmp.get_natoms()
        rvy = lmp.extract_variable("rvy")
        ke = lmp.extract_compute("ke", 0, 0)
        v = lmp.numpy.extract_atom("v")[: lmp.extract_setting("nlocal")]
        vmax = float(max(math.sqrt(a * a + b * b) for a, b, _ in v))
        nlocal = lmp.extract_setting("nlocal")
        checks.append({"atoms_before": natoms, "atoms_after": after, "rock_vy": rvy,
                       "kinetic_energy": ke, "max_speed": vmax, "nlocal": nlocal})
        lmp.close()
    k = walls.index(statistics.median_low(walls))
    n = checks[k]["atoms_after"]
    check = checks[k]
    ok = (all(c["atoms_after"] == c["atoms_before"] for c in checks)
          and all(math.isfinite(c["rock_vy"]) and math.isfinite(c["max_speed"]) for c in checks)
          and check["max_speed"] < 100.0)
    s_per_step = walls[k] / steps
    return {
        "discs": int(n), "steps": steps, "repeats": repeats, "wall_s": walls,
        "s_per_step": s_per_step, "us_per_particle_step": s_per_step / n * 1e6,
        "lammps_version": version,
        "settings": (f"LAMMPS GRANULAR, units si (t,m,s,kN as given), 2d, pair granular hooke "
                     f"k_n={K_NORMAL:g} damping velocity 0 (none), linear_history "
                     f"k_t={K_SHEAR:g} mu={FRICTION:g}, nve/sphere disc on mobile only, "
                     f"fixed-fixed excluded, neighbor {SKIN:g} {neighbor} delay 0 every 1 "
                     f"check yes, dt={DT:g}, 1 MPI rank, "
                     f"OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS', '')}"),
        "sane": bool(ok), "check": check,
    }


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--sizes", default="4000,40000")
    p.add_argument("--steps", type=int, default=200)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--neighbor", default="bin", choices=("bin", "multi"))
    p.add_argument("--json", default=None, help="write all results to this file")
    a = p.parse_args(argv)
    results = []
    for size in (int(s) for s in a.sizes.split(",") if s.strip()):
        r = measure(size, a.steps, a.repeats, a.neighbor)
        results.append(r)
        print(f"lammps {r['discs']:>7d} discs  {r['steps']} steps  "
              f"{r['s_per_step'] * 1e3:9.3f} ms/step  {r['us_per_particle_step']:7.3f} us/particle-step  "
              f"rock_vy={r['check']['rock_vy']:.3f}  sane={r['sane']}  (LAMMPS {r['lammps_version']})",
              flush=True)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(results, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
