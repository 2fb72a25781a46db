"""ParaView series: VTU frames written through meshio, collected in a PVD file.

A frame is up to five VTU files in ``series/``, each a block of the PVD collection
``series.pvd`` (its ``part`` and ``name``), at the frame's simulated time:

* ``discs``: one point (vertex cell) per disc at its centre, z = 0, with point data
  ``id``, ``radius`` (natural radius r, scene units), ``current_radius`` r (1 + eps),
  ``velocity`` (3 components, z = 0), ``angular_velocity``, ``rotation``, ``strain``
  (the uniform strain eps), ``strain_rate`` (d eps / dt), ``stress`` (the disc's uniform
  stress sigma = E eps / (1 - nu), plane stress, tension positive: docs/formulation.md
  §2), ``material`` and ``group``
  (indices into the names in ``series/legend.json``);
* ``contacts``: the listed contact pairs as line cells between the two disc centres
  (the force-chain view), cell data ``normal_force`` (compression positive),
  ``shear_force``, ``state`` (0 open, 1 stick, 2 slip) and ``penetration`` (dn, the
  overlap, positive when the discs overlap), ``disc_i``, ``disc_j``;
* ``fixed_springs`` (when the scene has any): a line cell from each spring's anchor to
  its point on the disc, cell data ``disc``, ``stiffness``, ``stretch`` (3 components,
  point minus anchor, zero for increment springs) and ``force`` on the disc;
* ``point_loads`` (when the scene has any): a vertex at each load's current point, point
  data ``disc`` and ``force`` (3 components);
* ``walls`` (when the scene has any): one line cell per wall segment at the frame's time,
  cell data ``wall`` (index into ``wall`` in ``legend.json``), ``segment`` and ``material``.
  Disc-wall contacts are lines of ``contacts`` from the disc centre to the nearest point
  of the segment, with ``disc_j`` = -1 and cell data ``wall_segment`` (-1 between discs).

In ParaView, a Glyph filter on ``discs`` with glyph type Sphere, scale array
``radius`` and scale factor 2 (the sphere source has radius 0.5) draws the discs in scene
units; a Tube filter on ``contacts`` with its radius varied by ``normal_force`` draws the
force chains (Threshold on ``state`` >= 1 keeps the closed contacts).

``series.pvd`` is rewritten (atomically) after every frame, so a stopped run leaves a
valid collection of the frames written; ``truncate`` cuts it back for a resume.
"""
from __future__ import annotations

import json
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

STATE_CODES = {"open": 0, "stick": 1, "slip": 2}
BLOCKS = ("discs", "contacts", "fixed_springs", "point_loads", "walls")


def _xyz(a: np.ndarray) -> np.ndarray:
    """(k, 2) -> (k, 3) with z = 0."""
    out = np.zeros((a.shape[0], 3))
    out[:, :2] = a
    return out


def disc_block(model):
    """meshio.Mesh of the discs (points with point data)."""
    import meshio
    s = model.state
    n = s.count
    point_data = {
        "id": np.arange(n, dtype=np.int64),
        "radius": s.radius.copy(),
        "current_radius": s.current_radius,
        "velocity": _xyz(s.velocity),
        "angular_velocity": s.angular_velocity.copy(),
        "rotation": s.rotation.copy(),
        "strain": s.strain.copy(),
        "strain_rate": s.strain_rate.copy(),
        "stress": disc_stress(s),
        "material": np.asarray(s.material, dtype=np.int64).copy(),
        "group": np.unique(_groups(model), return_inverse=True)[1].astype(np.int64).reshape(n),
    }
    cells = [("vertex", np.arange(n, dtype=np.int64)[:, None])]
    return meshio.Mesh(_xyz(s.position), cells, point_data=point_data)


def disc_stress(state) -> np.ndarray:
    """(n,) uniform stress of each disc, sigma = E eps / (1 - nu) (plane stress)."""
    return state.young * state.strain / (1.0 - state.poisson)


def contact_block(model):
    """meshio.Mesh of the contacts: line cells between disc centres with cell data."""
    import meshio
    c = model.contacts
    state = np.zeros(len(c), dtype=np.int64)
    for name, code in STATE_CODES.items():
        state[c.state == name] = code
    pairs = np.asarray(c.pairs, dtype=np.int64).reshape(-1, 2)
    cell_data = {"normal_force": [c.normal_force.astype(float)],
                 "shear_force": [c.shear_force.astype(float)],
                 "state": [state], "penetration": [c.penetration.astype(float)],
                 "disc_i": [pairs[:, 0].copy()], "disc_j": [pairs[:, 1].copy()]}
    points, lines = model.state.position, pairs
    if c.wall is not None:          # disc-wall contacts: a line to the nearest wall point
        cell_data["wall_segment"] = [c.wall.astype(np.int64)]
        on_wall = c.wall >= 0
        n = model.state.count
        points = np.concatenate([points, c.wall_point[on_wall]])
        lines = pairs.copy()
        lines[on_wall, 1] = n + np.arange(int(on_wall.sum()))
    return meshio.Mesh(_xyz(points), [("line", lines)], cell_data=cell_data)


def wall_block(model):
    """meshio.Mesh of the walls (one line cell per segment, at the frame's time), or None."""
    import meshio
    walls = model.scene.walls
    if walls.count == 0:
        return None
    from .motion import WallSet
    start, end = WallSet(walls).segments(model.time)
    s = walls.count
    lines = np.column_stack([np.arange(s), np.arange(s, 2 * s)]).astype(np.int64)
    return meshio.Mesh(_xyz(np.concatenate([start, end])), [("line", lines)],
                       cell_data={"wall": [walls.wall.astype(np.int64)],
                                  "segment": [np.arange(s, dtype=np.int64)],
                                  "material": [walls.material.astype(np.int64)]})


def spring_block(model):
    """meshio.Mesh of the fixed springs (anchor -> point lines), or None."""
    import meshio
    term = model.term("fixed_spring")
    if term is None or term.count == 0:
        return None
    ctx = model.context()
    k = term.count
    point, anchor = term.point(ctx), term.params["anchor"]
    stretch = term.stretch(ctx)
    force = -term.params["stiffness"][:, None] * stretch
    pts = _xyz(np.concatenate([anchor, point]))
    lines = np.column_stack([np.arange(k), np.arange(k, 2 * k)]).astype(np.int64)
    cell_data = {"disc": [term.disc.astype(np.int64)], "stiffness": [term.params["stiffness"].copy()],
                 "stretch": [_xyz(stretch)], "force": [_xyz(force)]}
    return meshio.Mesh(pts, [("line", lines)], cell_data=cell_data)


def load_block(model):
    """meshio.Mesh of the point loads (vertices at their current points), or None."""
    import meshio
    term = model.term("point_load")
    if term is None or term.count == 0:
        return None
    k = term.count
    return meshio.Mesh(_xyz(term.point(model.context())),
                       [("vertex", np.arange(k, dtype=np.int64)[:, None])],
                       point_data={"disc": term.disc.astype(np.int64),
                                   "force": _xyz(term.force_at(model.time))})


def _groups(model) -> np.ndarray:
    """(n,) group name of each disc ("" for none)."""
    g = np.asarray(model.state.group, dtype=str)
    return g if g.shape[0] == model.state.count else np.full(model.state.count, "")


def _group_names(model) -> list[str]:
    """The names the ``group`` indices refer to (sorted, as np.unique gives them)."""
    return [str(x) for x in np.unique(_groups(model))]


class SeriesWriter:
    """Writes frames into ``out/series/`` and keeps ``out/series.pvd`` listing them."""

    def __init__(self, out: Path, model, resume_step: int | None = None):
        """A new series, or (``resume_step``) the frames up to that step kept and the
        later ones removed (a resume continues after it)."""
        self.out = Path(out)
        self.dir = self.out / "series"
        self.dir.mkdir(parents=True, exist_ok=True)
        self.pvd = self.out / "series.pvd"
        self.entries: list[dict] = []
        if resume_step is not None and self.pvd.is_file():
            self.entries = [e for e in read_pvd(self.pvd) if e["step"] <= resume_step]
            kept = {e["file"] for e in self.entries}
            for f in self.dir.glob("*.vtu"):
                if f"series/{f.name}" not in kept:
                    f.unlink()
            write_pvd(self.pvd, self.entries)       # (a resume may write no frame after them)
        else:
            for f in self.dir.glob("*.vtu"):
                f.unlink()
        legend = {"material": list(model.scene.materials.names), "group": _group_names(model),
                  "state": STATE_CODES}
        if model.scene.walls.count:
            legend["wall"] = list(model.scene.walls.names)
        (self.dir / "legend.json").write_text(json.dumps(legend, indent=2) + "\n")

    def write(self, model) -> None:
        import meshio
        step = model.step_count
        if self.entries and self.entries[-1]["step"] == step:
            return                                   # this step's frame is written
        blocks = {"discs": disc_block(model), "contacts": contact_block(model),
                  "fixed_springs": spring_block(model), "point_loads": load_block(model),
                  "walls": wall_block(model)}
        for part, name in enumerate(BLOCKS):
            mesh = blocks[name]
            if mesh is None:
                continue
            rel = f"series/{name}_{step:09d}.vtu"
            meshio.write(self.out / rel, mesh, file_format="vtu")
            self.entries.append({"time": float(model.time), "step": step, "part": part,
                                 "name": name, "file": rel})
        write_pvd(self.pvd, self.entries)


def write_pvd(path: Path, entries: list[dict]) -> None:
    """The PVD collection (atomic replace)."""
    root = ET.Element("VTKFile", type="Collection", version="0.1", byte_order="LittleEndian")
    coll = ET.SubElement(root, "Collection")
    for e in entries:
        ET.SubElement(coll, "DataSet", timestep=repr(e["time"]), group="", part=str(e["part"]),
                      name=e["name"], file=e["file"])
    ET.indent(root)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text('<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n")
    os.replace(tmp, path)


def read_vtu(path: Path):
    """The meshio mesh of one VTU frame. meshio's VTU reader itself, not ``meshio.read``,
    which prints and ends the process on a file it cannot read: the reader raises, and the
    callers make that a one-line error."""
    import meshio
    return meshio.vtu.read(str(path))


def read_pvd(path: Path) -> list[dict]:
    """The entries of a PVD collection written by ``write_pvd`` (time, step, part, name, file)."""
    out = []
    for ds in ET.parse(path).getroot().iter("DataSet"):
        f = ds.get("file")
        out.append({"time": float(ds.get("timestep")), "part": int(ds.get("part", 0)),
                    "name": ds.get("name", ""), "file": f,
                    "step": int(Path(f).stem.rsplit("_", 1)[1])})
    return out
