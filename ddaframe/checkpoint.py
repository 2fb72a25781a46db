"""Checkpoints: the full state of a run, written atomically, and an exact restart.

A checkpoint is two files in ``DIR/checkpoints/``: ``step_NNNNNNNNN.npz`` (every array of
``Model.state_dict()`` and of the probe recorder's ``state_dict()``, under their nested
keys joined by "/") and ``step_NNNNNNNNN.json`` (their numbers, and time, step, dt, the
resolved scene, the SHA-256 of every file the scene reads, the package version and the
SHA-256 of the ``.npz``). The state dicts are the only description of the state: this
module knows none of its fields. Each file is written to a temporary name, flushed,
fsynced and renamed, the ``.json`` last, so a checkpoint is complete when its ``.json``
exists and the checksum matches; ``latest`` skips any other. The last ``keep``
checkpoints are kept.

The restart is exact: restoring every array the next step reads gives the same
arithmetic as the run that was not interrupted (tests/run/test_checkpoint.py compares the
final state and the history bitwise). A restart is refused when a file the scene reads
changed since the run read it (``check_input_files``).
"""
from __future__ import annotations

import hashlib
import io
import json
import os
from pathlib import Path

import numpy as np

from .errors import SceneError

FORMAT = 2
_SEP = "/"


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


def flatten(tree: dict, prefix: str = "") -> tuple[dict, dict]:
    """(arrays, numbers) of a nested state dict: arrays under "a/b/c" keys, the rest (numbers,
    None) in a nested dict of the same shape."""
    arrays, numbers = {}, {}
    for key, value in tree.items():
        if _SEP in key:
            raise ValueError(f"state key {key!r} contains {_SEP!r}")
        if isinstance(value, dict):
            a, n = flatten(value, prefix + key + _SEP)
            arrays.update(a)
            numbers[key] = n
        elif isinstance(value, np.ndarray):
            arrays[prefix + key] = value
        else:
            numbers[key] = value.item() if isinstance(value, np.generic) else value
    return arrays, numbers


def unflatten(arrays: dict, numbers: dict) -> dict:
    """The nested state dict of ``flatten``'s (arrays, numbers)."""
    tree = _copy_tree(numbers)
    for key, value in arrays.items():
        *path, leaf = key.split(_SEP)
        node = tree
        for part in path:
            node = node.setdefault(part, {})
        node[leaf] = value
    return tree


def _copy_tree(tree: dict) -> dict:
    return {k: _copy_tree(v) if isinstance(v, dict) else v for k, v in tree.items()}


def save(model, directory: Path, probes=None, keep: int = 3, extra: dict | None = None) -> Path:
    """Write a checkpoint of ``model`` (and of the probe recorder) into ``directory``;
    ``extra`` goes into the metadata as it is."""
    from . import __version__
    directory.mkdir(parents=True, exist_ok=True)
    state = {"model": model.state_dict()}
    if probes is not None:
        state["probes"] = probes.state_dict()
    arrays, numbers = flatten(state)
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    data = buf.getvalue()
    stem = f"step_{model.step_count:09d}"
    _atomic_write(directory / f"{stem}.npz", data)
    meta = {"format": FORMAT, "ddaframe": __version__, "step": model.step_count, "time": model.time,
            "dt": model.dt, "steps_planned": model.steps_planned, "state": numbers,
            "scene": model.scene.raw, "input_files": model.scene.input_files,
            "sha256": hashlib.sha256(data).hexdigest(), **(extra or {})}
    _atomic_write(directory / f"{stem}.json", json.dumps(meta).encode())
    for old in sorted(directory.glob("step_*.json"))[:-keep]:
        old.unlink()
        old.with_suffix(".npz").unlink(missing_ok=True)
    return directory / f"{stem}.json"


#: what the metadata of a checkpoint holds, by type (``save``; ``extra`` adds the command's)
META_FIELDS = {"format": int, "step": int, "time": float, "state": dict, "scene": dict, "sha256": str}


def _meta_problem(meta) -> str | None:
    """Why ``meta`` is not a checkpoint's metadata, or None."""
    if not isinstance(meta, dict):
        return f"of type {type(meta).__name__}, not a mapping"
    for key, kind in META_FIELDS.items():
        value = meta.get(key)
        if isinstance(value, bool) or not isinstance(value, (int, float) if kind is float else kind):
            return f"{key} is {value!r}"
    steps = meta.get("steps_planned")
    if steps is not None and (isinstance(steps, bool) or not isinstance(steps, int)):
        return f"steps_planned is {steps!r}"
    for key in ("checkpoint_every", "keep", "log_every"):      # (the command's, taken over on resume)
        value = meta.get(key)
        if value is not None and (isinstance(value, bool) or not isinstance(value, int) or value < 1):
            return f"{key} is {value!r}"
    for key in ("scene_path", "log_json"):
        if meta.get(key) is not None and not isinstance(meta[key], str):
            return f"{key} is {meta[key]!r}"
    if not isinstance(meta.get("input_files", {}), dict):       # (older checkpoints lack it)
        return f"input_files is {meta['input_files']!r}"
    return None


def latest(directory: Path):
    """(metadata, arrays) of the newest complete checkpoint with a matching checksum and
    whole metadata (``META_FIELDS``), or None."""
    for meta_path in sorted(directory.glob("step_*.json"), reverse=True):
        try:
            meta = json.loads(meta_path.read_text())
            if _meta_problem(meta) is not None:
                continue
            data = meta_path.with_suffix(".npz").read_bytes()
            if hashlib.sha256(data).hexdigest() != meta["sha256"] or meta.get("format") != FORMAT:
                continue
            with np.load(io.BytesIO(data)) as z:
                arrays = {k: z[k] for k in z.files}
        except (OSError, ValueError, KeyError, json.JSONDecodeError):
            continue
        return meta, arrays
    return None


def restore(model, meta: dict, arrays: dict, probes=None) -> None:
    """Put a checkpoint's state into a model built from the checkpoint's scene, whose files
    must be those the run read (``check_input_files``)."""
    check_input_files(meta, model)
    state = unflatten(arrays, meta["state"])
    model.load_state_dict(state["model"])
    if probes is not None:
        probes.load_state_dict(state["probes"])


def check_input_files(meta: dict, model) -> None:
    """A one-line SceneError unless the files the model's scene reads (disc files, series
    frames, tables, plugin files) have the contents the checkpoint's run read (their
    SHA-256, ``ResolvedScene.input_files``): resumed on other contents, the run would mix
    them into the state it reached."""
    then, now = meta.get("input_files", {}), model.scene.input_files
    for path in [*now, *(p for p in then if p not in now)]:
        if path not in then:
            problem = (f"the scene reads {path}, which the checkpoint does not record (written "
                       f"before checkpoints recorded the files a scene reads)")
        elif path not in now:
            problem = f"the run read {path}, which the scene no longer reads"
        elif then[path] != now[path]:
            problem = (f"{path} has changed since the run read it (SHA-256 {then[path][:12]}... "
                       f"then, {now[path][:12]}... now)")
        else:
            continue
        raise SceneError(f"resume: {problem}; allowed: the files as the run read them, or a new "
                         f"run of the changed scene (ddaframe run ... --overwrite)")
