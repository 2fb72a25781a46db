"""Run outputs: a history CSV appended as the run goes, and the final state.

Units follow the scene (the paper's t, m, s, kN: energies in kN m).
"""
from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

HISTORY_COLUMNS = [
    ("step", "-"), ("time", "s"), ("kinetic", "kN m"), ("strain", "kN m"), ("contact", "kN m"),
    ("gravity", "kN m"), ("spring", "kN m"), ("work", "kN m"), ("total", "kN m"),
    ("candidates", "-"), ("contacts", "-"), ("slipping", "-"), ("contact_iterations", "-"),
    ("solver_iterations", "-"), ("newton_iterations", "-"), ("residual", "-"), ("backward_error", "-"), ("cuts", "-"), ("penetration_ratio", "-"),
    ("displacement_ratio", "-"), ("energy_growth", "-"),
]
#: the extra columns of error-controlled runs (time.tolerance): the last step taken, the
#: attempts redone before it was accepted, and its error estimate / its share (<= 1)
STEPPING_COLUMNS = [("dt", "s"), ("rejected", "-"), ("error_ratio", "-")]


class HistoryWriter:
    """history.csv: one header row ``name [unit]``, one row per reported step, flushed.

    The columns are HISTORY_COLUMNS, then STEPPING_COLUMNS in error-controlled runs
    (``stepping``), then, with a ``probes`` recorder, the signal behind each probe
    (``ProbeRecorder.signal_columns``), read from its last sample (so the recorder is
    called before ``write``)."""

    def __init__(self, path: Path, resume_step: int | None = None, probes=None, stepping: bool = False):
        """A new file with its header, or (``resume_step``) the rows up to that step kept and
        more rows after them (a resume continues after it)."""
        self._probes = probes
        self._columns = HISTORY_COLUMNS + (STEPPING_COLUMNS if stepping else [])
        append = resume_step is not None and Path(path).is_file()
        if append:
            _truncate_history(path, resume_step)
        self._fh = open(path, "a" if append else "w", newline="")
        self._csv = csv.writer(self._fh)
        if not append:
            cols = self._columns + (probes.signal_columns() if probes is not None else [])
            self._csv.writerow([f"{n} [{u}]" for n, u in cols])

    def write(self, model) -> None:
        e, s = model.energy(), model.last_stats
        row = {"step": model.step_count, "time": model.time, **e, "candidates": s.candidates,
               "contacts": s.closed, "slipping": s.slipping,
               "contact_iterations": s.contact_iterations,
               "solver_iterations": s.solver_iterations, "newton_iterations": s.newton_iterations,
               "residual": s.residual,
               "backward_error": s.backward_error, "cuts": s.cuts,
               "penetration_ratio": s.penetration_ratio, "displacement_ratio": s.displacement_ratio,
               "energy_growth": s.energy_growth, "dt": s.dt, "rejected": s.rejected,
               "error_ratio": s.error_ratio}
        values = [_fmt(row[n]) for n, _ in self._columns]
        if self._probes is not None:
            values += [_fmt(v) for v in self._probes.signals()]
        self._csv.writerow(values)
        self._fh.flush()

    def close(self) -> None:
        self._fh.close()


def read_history(path: Path) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    """history.csv -> ({column: values}, {column: unit}), the header's ``name [unit]`` split."""
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        raise ValueError(f"{path}: empty file")
    names, units = [], {}
    for head in rows[0]:
        name, _, unit = head.partition(" [")
        names.append(name)
        units[name] = unit.rstrip("]")
    data = np.array([[float(x) for x in r] for r in rows[1:] if r], dtype=float).reshape(-1, len(names))
    return {n: data[:, k] for k, n in enumerate(names)}, units


def _fmt(v) -> str:
    return repr(float(v)) if isinstance(v, float) else str(v)


def write_final_state(model, path: Path) -> None:
    """final_state.csv: one row per disc id."""
    s = model.state
    names = model.scene.materials.names
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["id", "x [m]", "y [m]", "radius [m]", "rotation [rad]", "strain [-]",
                    "vx [m/s]", "vy [m/s]", "angular_velocity [rad/s]", "strain_rate [1/s]",
                    "material", "group"])
        cols = np.column_stack([s.position, s.radius, s.rotation, s.strain, s.velocity,
                                s.angular_velocity, s.strain_rate]).tolist()   # Python floats
        for k, row in enumerate(cols):   # output only, after the run
            w.writerow([k, *map(repr, row), names[s.material[k]], str(s.group[k])])


def write_contacts(model, path: Path) -> None:
    """contacts.csv: the contact pairs of the last step with their forces and states."""
    c = model.contacts
    extra = sorted(c.outputs)           # the laws' other outputs (rolling moment, bonds, ...)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        walls = [] if c.wall is None else ["wall", "segment"]   # j = -1 on a wall
        w.writerow(["i", "j", *walls, "state", "normal_force [kN]", "shear_force [kN]", "penetration [m]",
                    *(f"{k} [{c.units.get(k, '?')}]" for k in extra)])
        columns = [np.asarray(c.outputs[k], dtype=float) for k in extra]
        names = model.scene.walls.names
        for k, row in enumerate(zip(c.pairs[:, 0], c.pairs[:, 1], c.state, c.normal_force, c.shear_force,
                                    c.penetration)):
            on = []
            if c.wall is not None:
                s = int(c.wall[k])
                on = ["", -1] if s < 0 else [names[model.scene.walls.wall[s]], s]
            w.writerow([int(row[0]), int(row[1]), *on, row[2], repr(float(row[3])), repr(float(row[4])),
                        repr(float(row[5])), *(repr(float(col[k])) for col in columns)])


def json_default(o):
    """``json.dumps(default=...)`` for what the outputs hold: numpy arrays and numbers, paths."""
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, Path):
        return str(o)
    raise TypeError(type(o))


def json_ready(data):
    """``data`` with every number that is not finite as None: JSON has no NaN or infinity
    (a probe whose time a stopped run did not reach is NaN)."""
    if isinstance(data, dict):
        return {k: json_ready(v) for k, v in data.items()}
    if isinstance(data, (list, tuple)):
        return [json_ready(v) for v in data]
    if isinstance(data, np.ndarray):
        return json_ready(data.tolist())
    if isinstance(data, (float, np.floating)) and not np.isfinite(data):
        return None
    return data


def json_text(data) -> str:
    """The JSON the outputs write (``write_json``, ``ddaframe terms --json``): valid JSON,
    numbers that are not finite written null."""
    return json.dumps(json_ready(data), indent=2, default=json_default, allow_nan=False)


def write_json(path: Path, data) -> None:
    Path(path).write_text(json_text(data) + "\n")


def _whole_row_step(line: bytes, fields: int) -> int | None:
    """The step of a whole history row (ended by its newline, the header's number of
    fields, a step number first), or None: what a crash or a full disk leaves at the end
    of the file (a torn row, zeros) is not a row."""
    if not line.endswith(b"\n") or line.count(b",") != fields - 1:
        return None
    first = line.split(b",", 1)[0]
    return int(first) if first.isdigit() else None


def rewrite_lines(path: Path, select) -> None:
    """Rewrite ``path`` with ``select(lines)`` of its lines (bytes, each with its line end),
    through a temporary file renamed over it: what a resume cuts back (the history, the
    --log-json file)."""
    kept = select(path.read_bytes().splitlines(keepends=True))
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_bytes(b"".join(kept))
    tmp.replace(path)


def _truncate_history(path: Path, step: int) -> None:
    """Keep the header and the whole rows up to ``step`` (``_whole_row_step``)."""
    def select(lines):          # (the csv rows end in \r\n)
        fields = lines[0].count(b",") + 1 if lines else 0
        steps = [_whole_row_step(ln, fields) for ln in lines[1:]]
        return lines[:1] + [ln for ln, k in zip(lines[1:], steps) if k is not None and k <= step]
    rewrite_lines(path, select)


#: what ddaframe writes into an output directory (``ddaframe plot``: plots/ by default)
OUTPUT_NAMES = ("history.csv", "final_state.csv", "contacts.csv", "summary.json", "scene.resolved.json",
                "manifest.json", "series.pvd", "series", "checkpoints", "plots")

#: the files ddaframe writes in the folders of ``OUTPUT_NAMES`` (glob patterns): the series'
#: frames and legend, the checkpoints (with an interrupted write's ``.tmp``), the figures of
#: ``ddaframe plot`` (``plots.run_figures``). Other files there are the user's.
OUTPUT_FOLDERS = {"series": ("*.vtu", "legend.json"),
                  "checkpoints": ("step_*.npz", "step_*.json", "step_*.tmp"),
                  "plots": ("energy.png", "contacts.png", "probes.png", "force_chains.png")}


def _folder_outputs(folder: Path) -> set[Path]:
    """The files in ``folder`` (a folder of ``OUTPUT_FOLDERS``) that match its patterns."""
    return {p for pattern in OUTPUT_FOLDERS[folder.name] for p in folder.glob(pattern) if p.is_file()}


def writable_problem(folder: Path) -> str | None:
    """Why no file can be made in the existing directory ``folder`` (tried with a temporary
    file, removed at once), or None."""
    import tempfile
    try:
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        return f"cannot write in {folder} ({exc.strerror or exc})"
    return None


def folder_problem(out: Path) -> str | None:
    """Why the directory ``out`` cannot be used for outputs (checked before anything is
    written), or None: it is a file, or the nearest of it and its parents that exists is a
    file or a directory no file can be made in."""
    out = Path(out)
    try:
        if out.exists() and not out.is_dir():
            return f"{out} exists and is not a directory"
        base = out
        while not base.exists() and base != base.parent:
            base = base.parent
    except OSError as exc:      # a name the file system refuses (longer than it allows)
        return f"{out} cannot be used ({exc.strerror or exc})"
    if not base.is_dir():
        return f"{out} cannot be made: {base} is a file, not a directory"
    return writable_problem(base) if base != out else None


def read_manifest(out: Path) -> dict | None:
    """The manifest of the run in ``out`` (``write_manifest``), or None where there is none,
    or it is not a readable JSON mapping (a run killed before its end has none)."""
    try:
        manifest = json.loads((out / "manifest.json").read_text())
    except (OSError, ValueError):
        return None
    return manifest if isinstance(manifest, dict) else None


def finished_run(out: Path) -> bool:
    """Whether the manifest in ``out`` says its run finished."""
    manifest = read_manifest(out)
    return manifest is not None and manifest.get("finished") is True


def clear_outputs(out: Path) -> None:
    """Remove a previous run's outputs from ``out`` (``ddaframe run --overwrite``): the
    files its manifest lists (the directory as that run ended, its ``--log-json`` file
    too) and the files of ``OUTPUT_NAMES`` there (a killed run has no manifest; in its
    folders those of ``OUTPUT_FOLDERS``), and the folders left empty. Other files are the
    user's and are kept: put there after the run ended, or before the first run (a scene
    folder with its own ``plots/``)."""
    manifest = read_manifest(out) or {}
    listed = list(manifest.get("files", {})) if isinstance(manifest.get("files"), dict) else []
    folders = set()
    for rel in listed:
        path = out / rel
        if path.is_file() and path.resolve().is_relative_to(out.resolve()):
            path.unlink()
            folders.update(p for p in path.parents if p != out and p.is_relative_to(out))
    for name in OUTPUT_NAMES:
        path = out / name
        if path.is_dir() and name in OUTPUT_FOLDERS:
            for file in _folder_outputs(path):
                file.unlink()
                folders.add(path)
        elif path.is_file() and name not in OUTPUT_FOLDERS:
            path.unlink()
    for path in sorted(folders, key=lambda p: len(p.parts), reverse=True):
        if path.is_dir() and not any(path.iterdir()):     # the folders they leave empty
            path.rmdir()


def run_files(out: Path, also=()) -> list[Path]:
    """The files a run wrote into ``out``: those of ``OUTPUT_NAMES`` (in its folders those of
    ``OUTPUT_FOLDERS``) and of ``also`` (its ``--log-json`` file) that are in it, sorted;
    not the files the user keeps there (the scene, notes, their own figures in a
    ``plots/``), which ``--overwrite`` must leave."""
    paths = set()
    for name in OUTPUT_NAMES:
        path = out / name
        if path.is_dir() and name in OUTPUT_FOLDERS:
            paths.update(_folder_outputs(path))
        elif path.is_file() and name not in OUTPUT_FOLDERS:
            paths.add(path)
    root = out.resolve()
    for extra in also:
        path = Path(extra)
        if path.is_file() and path.resolve().is_relative_to(root):
            paths.add(out / path.resolve().relative_to(root))
    return sorted(p for p in paths if p.name != "manifest.json" or p.parent != out)


def write_manifest(out: Path, finished: bool, stopped: str | None, also=(),
                   input_files: dict | None = None) -> None:
    """``manifest.json``: every file the run wrote into the output directory (``run_files``:
    bytes and SHA-256), the package version, how the run ended and ``input_files``, the
    SHA-256 of every file the scene read (``ResolvedScene.input_files``). Written last, so a
    directory without it holds an interrupted run."""
    import hashlib

    from . import __version__
    files = {}
    for path in run_files(out, also):
        digest = hashlib.sha256(path.read_bytes()).hexdigest()
        files[str(path.relative_to(out))] = {"bytes": path.stat().st_size, "sha256": digest}
    write_json(out / "manifest.json", {"ddaframe": __version__, "finished": finished,
                                       "stopped": stopped, "files": files,
                                       "input_files": dict(input_files or {})})

