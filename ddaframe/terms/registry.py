"""Name -> term class registry, with plugin loading.

Plugins are ordinary Python modules that define ``Term`` subclasses decorated with
``@register``. They are loaded only from places named explicitly: the entry-point
group ``ddaframe.terms`` of installed distributions, or the scene's ``plugins:`` list
(module names or .py file paths).
"""
from __future__ import annotations

import contextlib
import importlib
import importlib.util
import inspect
import sys
from pathlib import Path

import numpy as np

from ..errors import PluginError
from .base import SCENE_PARTS, STORED_ENERGY_KEYS, Param, Phase, StateField, Support, Term

ENTRY_POINT_GROUP = "ddaframe.terms"

_REGISTRY: dict[str, type[Term]] = {}
_entry_points_loaded = False
_broken_entry_points: dict[str, str] = {}     # entry point -> why it did not load
_current_origin: list[str] = []
_PLUGIN_MODULE_PREFIX = "ddaframe_plugin_"      # module names of plugins loaded from files


def register(cls: type[Term]) -> type[Term]:
    """Class decorator: add a Term subclass to the registry under ``cls.name``."""
    if not (isinstance(cls, type) and issubclass(cls, Term)):
        raise PluginError(f"register: {cls!r} is not a subclass of ddaframe.terms.Term")
    if not cls.name or not cls.name.isidentifier():
        raise PluginError(f"register: term class {cls.__qualname__} needs a `name` that is an identifier; got {cls.name!r}")
    if not isinstance(cls.support, Support) or not isinstance(cls.phase, Phase):
        raise PluginError(f"register: term {cls.name!r} must declare support (Support) and phase (Phase)")
    if cls.symmetric is not True:
        raise PluginError(f"register: term {cls.name!r} declares symmetric = {cls.symmetric!r}; allowed: True "
                          f"(K is the Hessian of the term's energy, and the step's solvers need it symmetric)")
    _check_declarations(cls)
    if _current_origin:
        cls.origin = _current_origin[-1]
    old = _REGISTRY.get(cls.name)
    if old is not None and old is not cls:
        if _source(old) == _source(cls) and old.__qualname__ == cls.__qualname__:
            return cls          # the same file imported again (entry point and scene path)
        raise PluginError(
            f"term name {cls.name!r} is already registered by {old.__module__} ({old.origin}); "
            f"{cls.__module__} cannot register it again")
    _REGISTRY[cls.name] = cls
    return cls


@contextlib.contextmanager
def isolated():
    """Within the ``with`` block, terms may be registered and plugin files loaded; after
    it the registry and the loaded plugin modules are as before (for tests: a plugin
    loaded by one test does not stay registered for the next).

        with ddaframe.terms.registry.isolated():
            Model.from_dict(scene_with_plugins).run()
    """
    registered_terms()                    # entry points loaded, so the snapshot holds them
    saved = dict(_REGISTRY)
    modules = {k: v for k, v in sys.modules.items() if k.startswith(_PLUGIN_MODULE_PREFIX)}
    try:
        yield
    finally:
        _REGISTRY.clear()
        _REGISTRY.update(saved)
        for key in [k for k in sys.modules if k.startswith(_PLUGIN_MODULE_PREFIX)]:
            del sys.modules[key]
        sys.modules.update(modules)


#: the dtypes a contact law's state field may have
STATE_DTYPES = ("bool", "float64")


def _check_declarations(cls) -> None:
    """A PluginError, one line naming the term and the declaration, for metadata the
    registry-wide tests and the scene builder would trip over later (a traceback, or a
    value read in a wrong type): the docstring, the slot of a contact law, the parameters
    (``Param``: bounds in order, a sample range within them, a default they allow) and the
    state fields (``StateField`` of a dtype in ``STATE_DTYPES``)."""
    from .contact_terms import SLOTS, ContactLaw
    name = cls.name
    if not (cls.__doc__ or "").strip():
        raise PluginError(f"register: term {name!r} has no docstring; allowed: a docstring stating its "
                          f"energy, K and F (docs/plugin-guide.md)")
    if issubclass(cls, ContactLaw) and cls.slot not in SLOTS:
        raise PluginError(f"register: contact law {name!r} declares slot {cls.slot!r}; allowed: "
                          f"{', '.join(SLOTS)}")
    if cls.reads is not None and cls.reads not in SCENE_PARTS:
        raise PluginError(f"register: term {name!r} reads {cls.reads!r}, which no scene has; allowed: "
                          f"{', '.join(SCENE_PARTS)} (terms: composed where a scene's `terms:` names it), "
                          f"or None (built from Python only)")
    if (cls.reads == "contact") != issubclass(cls, ContactLaw) and cls.reads is not None:
        raise PluginError(f"register: term {name!r} reads {cls.reads!r}; allowed: 'contact' for a contact "
                          f"law and only for one")
    if cls.stored_energy_key is not None and cls.stored_energy_key not in STORED_ENERGY_KEYS:
        raise PluginError(f"register: term {name!r} declares stored_energy_key {cls.stored_energy_key!r}; "
                          f"allowed: {', '.join(STORED_ENERGY_KEYS)} (the buckets of Model.energy()), or None")
    if not isinstance(cls.parameters, dict):
        raise PluginError(f"register: term {name!r}: parameters is a {type(cls.parameters).__name__}; "
                          f"allowed: a dict of names to Param(...)")
    for key, param in cls.parameters.items():
        where = f"register: term {name!r}: parameter {key!r}"
        if not (isinstance(key, str) and key.isidentifier()):
            raise PluginError(f"{where} is not an identifier; allowed: a name such as normal_stiffness")
        if not isinstance(param, Param):
            raise PluginError(f"{where} is {param!r}; allowed: Param(description, default=..., low=..., high=...)")
        if not (isinstance(param.shape, tuple) and all(isinstance(n, int) and n > 0 for n in param.shape)):
            raise PluginError(f"{where}: shape {param.shape!r}; allowed: () or a tuple of sizes, e.g. (2,)")
        if not param.low <= param.high:
            raise PluginError(f"{where}: low {param.low!r} is above high {param.high!r}; allowed: low <= high")
        lo, hi = param.sample_range()
        if not (np.isfinite(lo) and np.isfinite(hi) and param.low <= lo <= hi <= param.high):
            raise PluginError(f"{where}: sample range ({lo!r}, {hi!r}) is not within [low, high] = "
                              f"[{param.low!r}, {param.high!r}] in order; allowed: finite lo <= hi within the bounds")
        if param.default is not None and param.check(param.default) is not None:
            problem, allowed = param.check(param.default)
            raise PluginError(f"{where}: default {param.default!r} {problem}; allowed: {allowed}")
    for key, state in cls.state_fields.items():
        where = f"register: term {name!r}: state field {key!r}"
        if not isinstance(state, StateField):
            raise PluginError(f"{where} is {state!r}; allowed: StateField(dtype, initial, ...)")
        if state.dtype not in STATE_DTYPES:
            raise PluginError(f"{where} has dtype {state.dtype!r}; allowed: {', '.join(STATE_DTYPES)} "
                              f"(a force or displacement in an integer field would be truncated)")
    for key in getattr(cls, "slot_keys", ()):        # the keys the scene's slot gives the law
        if key not in cls.parameters:
            raise PluginError(f"register: contact law {name!r} takes {key!r} from its slot (slot_keys) "
                              f"but declares no parameter {key!r}; allowed: a Param {key!r} in its "
                              f"parameters, or slot_keys without it (e.g. slot_keys = () for a law "
                              f"whose stiffness comes from the materials)")


def _source(cls) -> str:
    try:
        return str(Path(inspect.getfile(cls)).resolve())
    except (TypeError, OSError):
        return cls.__module__ + "." + cls.__qualname__


def load_entry_points() -> None:
    """Load every term advertised in the ``ddaframe.terms`` entry-point group (once)."""
    global _entry_points_loaded
    if _entry_points_loaded:
        return
    _entry_points_loaded = True
    from importlib.metadata import entry_points

    for ep in entry_points(group=ENTRY_POINT_GROUP):
        dist = getattr(ep, "dist", None)
        origin = f"entry point {ep.name} ({dist.name if dist else ep.value})"
        _current_origin.append(origin)
        try:
            obj = ep.load()
        except (Exception, SystemExit) as exc:  # a broken plugin must not hide the others:
            _broken_entry_points[ep.name] = (f"entry point {ep.name!r} = {ep.value!r} cannot load: "
                                             f"{type(exc).__name__}: {exc}")     # (see broken_entry_points)
            continue
        finally:
            _current_origin.pop()
        if isinstance(obj, type) and issubclass(obj, Term) and obj.name not in _REGISTRY:
            obj.origin = origin
            register(obj)


def broken_entry_points() -> list[str]:
    """One line per installed plugin (entry point) that did not load, after
    ``load_entry_points``: the scenes that do not use it still run; ``ddaframe terms``
    warns of it and an unknown law's error names it."""
    return list(_broken_entry_points.values())


def load_plugin(spec: str) -> list[str]:
    """Import a plugin module by dotted name or by .py path; return the names it registered."""
    before = set(_REGISTRY)
    origin = f"scene plugin {spec}"
    _current_origin.append(origin)
    try:
        if spec.endswith(".py"):
            path = Path(spec)
            if not path.is_file():
                raise PluginError(f"plugins: file {spec!r} does not exist")
            mod_name = _PLUGIN_MODULE_PREFIX + path.stem
            if mod_name in sys.modules and getattr(sys.modules[mod_name], "__file__", None) == str(path):
                return []
            loader_spec = importlib.util.spec_from_file_location(mod_name, path)
            module = importlib.util.module_from_spec(loader_spec)
            sys.modules[mod_name] = module
            loader_spec.loader.exec_module(module)
        else:
            importlib.import_module(spec)
    except PluginError:
        raise
    except Exception as exc:
        raise PluginError(f"plugins: cannot load {spec!r}: {type(exc).__name__}: {exc}") from exc
    except SystemExit as exc:           # (sys.exit in the module: not the program's own exit)
        raise PluginError(f"plugins: cannot load {spec!r}: it called sys.exit({exc.code!r}) when "
                          f"imported") from exc
    finally:
        _current_origin.pop()
    return sorted(set(_REGISTRY) - before)


def get_term(name: str, field: str = "law") -> type[Term]:
    """Look a term up by name (loading entry points on first miss)."""
    if name not in _REGISTRY:
        load_entry_points()
    try:
        return _REGISTRY[name]
    except KeyError:
        raise PluginError(
            f"{field}: unknown term {name!r}; registered: {', '.join(sorted(_REGISTRY))}") from None


def registered_terms(include_entry_points: bool = True) -> dict[str, type[Term]]:
    if include_entry_points:
        load_entry_points()
    return dict(sorted(_REGISTRY.items()))


def terms_reading(part: str) -> list[type[Term]]:
    """Every registered term composed from scene ``part`` (``Term.reads``), in the order of
    registration (built-ins first, in the order of their modules; entry points loaded)."""
    load_entry_points()
    return [cls for cls in _REGISTRY.values() if cls.reads == part]
