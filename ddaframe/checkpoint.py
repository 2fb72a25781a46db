"""Checkpoints: the full state of a run, written atomically, and an exact restart.

A checkpoint is two files in ``DIR/checkpoints/``: ``step_NNNNNNNNN.npz`` (every array of
the model's state: discs, velocities and accelerations, strains, rotations, the contact
pairs with their committed states and the last step's contact set, the Verlet list, the
probes' records) and ``step_NNNNNNNNN.json`` (time, step, dt, the resolved scene, the
package version and the SHA-256 of the ``.npz``). Each file is written to a temporary
name, flushed, fsynced and renamed, the ``.json`` last, so a checkpoint is complete when
its ``.json`` exists and the checksum matches; ``latest`` skips any other. The last
``keep`` checkpoints are kept.

The restart is exact: restoring every array the next step reads gives the same
arithmetic as the run that was not interrupted (tests/test_checkpoint.py compares the
final state and the history bitwise).
"""
from __future__ import annotations

import hashlib
import io
import json
import os
from pathlib import Path

import numpy as np

from .contact.contacts import Contacts
from .contact.geometry import ContactGeometry
from .contact.state import ContactState
from .contact.topology import PairTopology

FORMAT = 1
_DISC = ("position", "rotation", "strain", "rate", "accel")
_GEOMETRY = ("i", "j", "distance", "dn0", "normal", "arms", "keys")


def _atomic_write(path: Path, data: bytes) -> None:
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as fh:
        fh.write(data)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _arrays(model, probes) -> dict:
    s = model.state
    a = {f"disc_{k}": getattr(s, k) for k in _DISC}
    a["initial_position"], a["last_d"] = model._initial_position, model._last_d
    stage = model.contact_stage
    if stage is not None:
        st = stage._state
        a["state_keys"] = st.keys
        a.update({f"state_{k}": v for k, v in st.committed.items()})
        a.update({f"verlet_{k}": v for k, v in stage.verlet.export()[0].items()})
        c = stage.current
        if c is not None:
            a.update({f"geometry_{k}": getattr(c.geometry, k) for k in _GEOMETRY})
            a["current_normal_force0"], a["current_normal_tangent"] = c.normal_force0, c.normal_tangent
            a["current_flips"] = c.flips
    if probes is not None:
        a["probe_time"] = np.array(probes.time)
        if probes.fields:
            a["probe_fields"], a["probe_radius"] = np.array(probes.fields), np.array(probes.radius)
        if probes.energy:
            a["probe_energy"] = np.array(probes.energy)
    return a


def save(model, directory: Path, probes=None, keep: int = 3, extra: dict | None = None) -> Path:
    """Write a checkpoint of ``model`` (and of the probe recorder) into ``directory``;
    ``extra`` goes into the metadata as it is."""
    from . import __version__
    directory.mkdir(parents=True, exist_ok=True)
    buf = io.BytesIO()
    np.savez(buf, **_arrays(model, probes))
    data = buf.getvalue()
    stem = f"step_{model.step_count:09d}"
    _atomic_write(directory / f"{stem}.npz", data)
    v = model.contact_stage.verlet if model.contact_stage is not None else None
    meta = {"format": FORMAT, "ddaframe": __version__, "step": model.step_count, "time": model.time,
            "dt": model.dt, "steps_planned": model.steps_planned, "work_of_loads": model.work_of_loads,
            "energy0": model._energy0, "energy_scale": model._energy_scale,
            "verlet": None if v is None else v.export()[1],
            "scene": model.scene.raw, "sha256": hashlib.sha256(data).hexdigest(), **(extra or {})}
    _atomic_write(directory / f"{stem}.json", json.dumps(meta).encode())
    for old in sorted(directory.glob("step_*.json"))[:-keep]:
        old.unlink()
        old.with_suffix(".npz").unlink(missing_ok=True)
    return directory / f"{stem}.json"


def latest(directory: Path):
    """(metadata, arrays) of the newest complete checkpoint with a matching checksum, or None."""
    for meta_path in sorted(directory.glob("step_*.json"), reverse=True):
        try:
            meta = json.loads(meta_path.read_text())
            data = meta_path.with_suffix(".npz").read_bytes()
            if hashlib.sha256(data).hexdigest() != meta["sha256"] or meta.get("format") != FORMAT:
                continue
            with np.load(io.BytesIO(data)) as z:
                arrays = {k: z[k] for k in z.files}
        except (OSError, ValueError, KeyError, json.JSONDecodeError):
            continue
        return meta, arrays
    return None


def restore(model, meta: dict, a: dict, probes=None) -> None:
    """Put a checkpoint's state into a model built from the checkpoint's scene."""
    s = model.state
    for k in _DISC:
        getattr(s, k)[...] = a[f"disc_{k}"]
    model._initial_position[...] = a["initial_position"]
    model._last_d = a["last_d"].copy()
    model.time, model.step_count = meta["time"], meta["step"]
    model.work_of_loads, model._energy0 = meta["work_of_loads"], meta["energy0"]
    model._energy_scale = meta["energy_scale"]
    stage = model.contact_stage
    if stage is not None:
        st = ContactState(stage._state.fields, a["state_keys"])
        st.committed = {k: a[f"state_{k}"].copy() for k in st.fields}
        st.revert()
        stage.verlet.load({k[len("verlet_"):]: v for k, v in a.items() if k.startswith("verlet_")},
                          meta["verlet"])
        current = None
        if "geometry_i" in a:
            geom = ContactGeometry(**{k: a[f"geometry_{k}"] for k in _GEOMETRY})
            current = Contacts(geom, st, PairTopology(s.count, geom.i, geom.j),
                               normal_force0=a["current_normal_force0"].copy(),
                               normal_tangent=a["current_normal_tangent"].copy(),
                               flips=a["current_flips"].copy())
        stage.resume(st, current, s.count)
    if probes is not None:
        probes.time = [float(t) for t in a["probe_time"]]
        probes.fields = list(a["probe_fields"]) if "probe_fields" in a else []
        probes.radius = list(a["probe_radius"]) if "probe_radius" in a else []
        probes.energy = [tuple(e) for e in a["probe_energy"]] if "probe_energy" in a else []
