"""Base class of all potential-energy terms, and the declared metadata they carry.

A term owns one kind of entity (every disc, points attached to discs, or contact
pairs) and gives, for all its entities at once:

* ``entities(ctx)``: (n_e, k) disc indices of each entity (k = 1 or 2);
* ``blocks(ctx)``: local stiffness K (n_e, 4k, 4k) (or None when K = 0) and load F (n_e, 4k);
* ``energy(ctx, d)``: potential energy (n_e,) as a function of the local increments
  d (n_e, 4k), quadratic within a step, so that F = -dPi/dD at D = 0, K = d2Pi/dD2.

The global system is sum(K) D = sum(F) (eq. 3 of Koike & Mikami 2000).

A term is composed from the part of the resolved scene it declares it ``reads``
(``from_scene``: the term, or None when the scene does not need it), so the Model
composes every registered term without knowing any by name (``ddaframe.composition``).
Contact laws (``ddaframe.terms.contact_terms.ContactLaw``) add the hooks the contact
stage calls.
"""
from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import Any, ClassVar

import numpy as np

from ..errors import SceneError


class Support(str, Enum):
    """What one entity of a term is."""

    DISC = "disc"      # one entity per disc
    POINT = "point"    # a material point attached to one disc
    PAIR = "pair"      # a contact pair of two discs


class Phase(str, Enum):
    """When the term's blocks change."""

    STEP = "step"            # fixed within a time step: assembled once per step
    ITERATION = "iteration"  # contact terms: re-added at every open-close iteration


@dataclass(frozen=True)
class Param:
    """A declared parameter of a term.

    ``shape`` () for scalars, (2,) for vectors; ``per_entity`` parameters may be given
    as one value or as an array with one row per entity. ``low``/``high`` bound the
    allowed values (inclusive unless ``open_low``) and the property tests draw from
    ``sample`` (defaults to [low, high] clipped to something finite).
    """

    description: str
    default: Any = None
    low: float = -np.inf
    high: float = np.inf
    shape: tuple = ()
    per_entity: bool = False
    open_low: bool = False
    sample: tuple[float, float] | None = None
    unit: str = ""
    #: the only values allowed (a flag: (0.0, 1.0)), or None for any in [low, high]
    choices: tuple[float, ...] | None = None

    def sample_range(self) -> tuple[float, float]:
        if self.sample is not None:
            return self.sample
        lo = self.low if np.isfinite(self.low) else -10.0
        hi = self.high if np.isfinite(self.high) else lo + 20.0
        return (lo, hi)

    def check(self, value: Any) -> tuple[str, str] | None:
        """(what is wrong, what is allowed) when ``value`` is not a valid value of the
        parameter, None when it is. The one check of a parameter value: ``resolve_parameters``
        (terms built from Python) and the scene builder (``contact.*.parameters``) use it."""
        arr = self._numbers(value)
        if arr is None:
            return "must be a number", self.allowed()
        if not (arr.shape == self.shape or (self.per_entity and arr.ndim == len(self.shape) + 1
                                            and arr.shape[1:] == self.shape)):
            what = (f"a list of {' x '.join(map(str, self.shape))} numbers" if self.shape
                    else "a single number")
            return f"must be {what}, not of shape {arr.shape}", self.allowed()
        if not np.all(np.isfinite(arr)):
            return "must be a finite number", self.allowed()
        if np.any(arr <= self.low) if self.open_low else np.any(arr < self.low):
            return f"must be {'>' if self.open_low else '>='} {self.low:g}", self.allowed()
        if np.any(arr > self.high):
            return f"must be <= {self.high:g}", self.allowed()
        if self.choices is not None and not np.all(np.isin(arr, self.choices)):
            return f"must be one of {', '.join(f'{c:g}' for c in self.choices)}", self.allowed()
        return None

    def allowed(self) -> str:
        """What the parameter allows, as text: 'number > 0 and <= 1', 'list of 2 numbers',
        '0 or 1'."""
        if self.choices is not None:
            return " or ".join(f"{c:g}" for c in self.choices)
        bounds = []
        if np.isfinite(self.low):
            bounds.append(f"{'>' if self.open_low else '>='} {self.low:g}")
        if np.isfinite(self.high):
            bounds.append(f"<= {self.high:g}")
        bound = " and ".join(bounds)
        if self.shape:
            text = f"list of {' x '.join(map(str, self.shape))} numbers" + (f", each {bound}" if bound else "")
        else:
            text = "number" + (f" {bound}" if bound else "")
        return text + (", or one such value per entity" if self.per_entity else "")

    def convert(self, value: Any) -> Any:
        """A checked value as terms hold it: a float, or a float array (vectors, and
        ``per_entity`` parameters)."""
        arr = np.asarray(value, dtype=float)
        return arr if (arr.ndim or self.per_entity) else float(arr)

    @staticmethod
    def _numbers(value: Any) -> np.ndarray | None:
        """``value`` as a float array, or None when it is not numbers (strings, booleans,
        None, mappings, ragged lists); integers too large for a float become inf."""
        if value is None or isinstance(value, (str, bytes, bool, np.bool_)):
            return None
        try:
            arr = np.asarray(value)
        except (TypeError, ValueError):
            return None
        if arr.dtype.kind in "iuf":
            return arr.astype(float)
        if arr.dtype.kind == "O" and all(isinstance(x, (int, np.integer)) and not isinstance(x, bool)
                                         for x in arr.flat):
            def as_float(x):
                try:
                    return float(x)
                except OverflowError:
                    return np.inf if x > 0 else -np.inf
            return np.array([as_float(x) for x in arr.flat]).reshape(arr.shape)
        return None


@dataclass(frozen=True)
class StateField:
    """Per-contact state a contact law keeps (trial/commit/revert, carried between steps)."""

    dtype: str
    initial: float = 0
    values: tuple | None = None            # discrete allowed values (for sampling)
    sample: tuple[float, float] = (-1.0, 1.0)
    description: str = ""


#: the buckets of ``Model.energy()`` a term's ``stored_energy`` goes to
STORED_ENERGY_KEYS = ("strain", "contact", "spring")
#: the parts of a resolved scene that step terms read, in assembly order (``composition``)
STEP_PARTS = ("discs", "gravity", "fixed_springs", "point_loads")
#: every part of a resolved scene terms are composed from (``Term.reads``; None: from
#: Python): the step parts, the contact laws' and the terms a scene names
SCENE_PARTS = STEP_PARTS + ("contact", "terms")


class Term:
    """Base class. Subclasses set the metadata below and implement the three methods."""

    name: ClassVar[str] = ""
    support: ClassVar[Support] = Support.DISC
    phase: ClassVar[Phase] = Phase.STEP
    role: ClassVar[str] = "body"           # "body", "normal" (normal contact law), "shear"
    #: K is the Hessian of the term's energy, so symmetric: the step's solvers (LDL^T, cg)
    #: need it, and ``register`` and the harness refuse a term that declares otherwise
    symmetric: ClassVar[bool] = True
    positive_semidefinite: ClassVar[bool] = True
    objective: ClassVar[bool] = False      # energy unchanged by a rigid motion of its discs
    #: the part of the resolved scene the term is composed from (a ``ResolvedScene``
    #: attribute: "discs", "gravity", "fixed_springs", "point_loads", "contact"; or "terms":
    #: composed only where the scene's ``terms:`` names it, with the parameters given
    #: there); None: the term is only built from Python
    reads: ClassVar[str | None] = None
    parameters: ClassVar[dict[str, Param]] = {}
    state_fields: ClassVar[dict[str, StateField]] = {}
    paper_equation: ClassVar[str] = ""
    #: bucket of Model.energy() that receives ``stored_energy`` ("strain", "spring",
    #: "contact"), None when the term stores no energy of the state (inertia, loads)
    stored_energy_key: ClassVar[str | None] = None
    #: an external load: Model accumulates its work F . D step by step
    does_work: ClassVar[bool] = False
    #: its F depends on the step's time (``start_force`` then differs from it)
    varies_in_time: ClassVar[bool] = False
    #: it takes energy out of the system in every parameter setting (a dashpot); the
    #: energy balance of a scene using it is then not compared with 0 (``ddaframe study``)
    dissipative: ClassVar[bool] = False
    #: its K is the mass term of the step (the ``auto`` solver compares the rest with it)
    inertial: ClassVar[bool] = False
    #: capability flag: K is diagonal; ``diagonal_blocks`` gives its diagonals (n_e, 4k) and
    #: the assembly never forms the 4k x 4k blocks (``blocks`` is derived from it)
    diagonal: ClassVar[bool] = False
    origin: ClassVar[str] = "builtin"

    def __init__(self, **params):
        self.params = self.resolve_parameters(params)

    @classmethod
    def resolve_parameters(cls, params: dict) -> dict:
        unknown = sorted(set(params) - set(cls.parameters))
        if unknown:
            raise SceneError(
                f"term {cls.name!r}: unknown parameter {unknown[0]!r}; allowed: "
                f"{', '.join(sorted(cls.parameters)) or 'none'}")
        out = {}
        for key, spec in cls.parameters.items():
            value = params.get(key, spec.default)
            if value is None:
                raise SceneError(f"term {cls.name!r}: parameter {key!r} is required ({spec.description})")
            wrong = spec.check(value)
            if wrong is not None:
                shown = " ".join(repr(value).split())
                shown = shown if len(shown) <= 80 else shown[:77] + "..."
                raise SceneError(f"term {cls.name!r}: parameter {key!r} {wrong[0]}; got {shown}; "
                                 f"allowed: {wrong[1]}")
            out[key] = spec.convert(value)
        return out

    # --- composition -----------------------------------------------------------------
    @classmethod
    def from_scene(cls, scene, state) -> "Term | None":
        """The term for ``scene`` (a ``ResolvedScene``) and the initial disc ``state``, or
        None when the scene does not need it. The default: for a term that reads "terms",
        the scene's ``terms:`` entry of its name (its parameters checked there), else not
        composed from scenes."""
        if cls.reads == "terms":
            params = dict(scene.terms).get(cls.name)
            return None if params is None else cls(**params)
        return None

    # --- the three methods every term implements ---------------------------------
    def entities(self, ctx) -> np.ndarray:
        raise NotImplementedError

    def blocks(self, ctx) -> tuple[np.ndarray | None, np.ndarray]:
        if self.diagonal:
            kd, f = self.diagonal_blocks(ctx)
            return (None if kd is None else diagonal_matrices(kd)), f
        raise NotImplementedError

    def diagonal_blocks(self, ctx) -> tuple[np.ndarray | None, np.ndarray]:
        """(diagonal of K (n_e, 4k) or None, F (n_e, 4k)) of a term with ``diagonal`` set."""
        raise NotImplementedError

    def energy(self, ctx, d: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def start_force(self, ctx) -> np.ndarray:
        """(n_e, 4k) the term's force on its entities in the state at the step's start,
        ``ctx.time``, without inertia (the start acceleration a0 of the integrators that
        need one, ``Model._forces``): by default its F at D = 0, which is that force where
        F does not depend on time. A term whose F is of the step's end (a load varying in
        time, ``PointLoad``) gives its value at ctx.time here."""
        return self.blocks(ctx)[1]

    def stored_energy(self, ctx) -> np.ndarray:
        """Energy the term holds in the current state (reported by Model.energy under
        ``stored_energy_key``): by default its energy at D = 0; contact laws, whose geometry
        is that of the last step's start, report what their last commit left."""
        ents = self.entities(ctx)
        return self.energy(ctx, np.zeros((ents.shape[0], 4 * ents.shape[1])))

    # --- helpers ----------------------------------------------------------------
    @classmethod
    def describe(cls) -> dict:
        """Every piece of metadata the term declares (``ddaframe terms --json``): its flags,
        each parameter's description, default, bounds (``allowed`` as text), shape and unit,
        and each state field's type, initial value and description."""
        return {
            "name": cls.name,
            "support": cls.support.value,
            "phase": cls.phase.value,
            "role": cls.role,
            "reads": cls.reads,
            "symmetric": cls.symmetric,
            "positive_semidefinite": cls.positive_semidefinite,
            "objective": cls.objective,
            "dissipative": cls.dissipative,
            "does_work": cls.does_work,
            "stored_energy_key": cls.stored_energy_key,
            "parameters": {k: {"description": p.description, "default": p.default, "allowed": p.allowed(),
                               "low": p.low, "high": p.high, "open_low": p.open_low, "shape": list(p.shape),
                               "per_entity": p.per_entity, "unit": p.unit}
                           for k, p in cls.parameters.items()},
            "state": {k: {"dtype": f.dtype, "initial": f.initial, "description": f.description}
                      for k, f in sorted(cls.state_fields.items())},
            "origin": cls.origin,
            "paper_equation": cls.paper_equation,
        }

    def __repr__(self) -> str:
        return f"<term {self.name}>"


def diagonal_matrices(diag: np.ndarray) -> np.ndarray:
    """(n, p, p) matrices with the (n, p) ``diag`` on their diagonals."""
    n, p = diag.shape
    k = np.zeros((n, p * p))
    k[:, ::p + 1] = diag
    return k.reshape(n, p, p)


def outer(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Batched outer product (n, p), (n, q) -> (n, p, q)."""
    return a[:, :, None] * b[:, None, :]
