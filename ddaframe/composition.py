"""Composition: the terms a scene needs, chosen by the registry and each term's metadata.

No term is named here. Every registered term declares the part of the resolved scene it
``reads`` and builds itself from it (``Term.from_scene``: the term, or None when the scene
does not need it):

* step terms, part by part in the order of ``STEP_PARTS`` and, within a part, in the order
  of registration (the order fixes the summation order of the step system, so results do
  not depend on which plugins are installed beside the built-ins); then the terms the
  scene names in ``terms:`` (``reads = "terms"``), in its order: a plugin's step term
  takes part, with its parameters, only where a scene asks for it;
* contact laws, slot by slot (``ddaframe.terms.contact_terms.SLOTS``): the law the scene
  names in ``contact.<slot>.law``, looked up in the registry (plugins included). They go
  to the contact stage, their one caller.
"""
from __future__ import annotations

import numpy as np

from .contact.bodies import Bodies
from .contact.stage import ContactStage
from .errors import SceneError
from .motion import WallSet
from .scene.resolved import ResolvedScene
from .state import DiscState
from .terms import SLOTS, ContactLaw, Phase, get_term, terms_reading
from .terms.base import STEP_PARTS



def initial_state(scene: ResolvedScene) -> DiscState:
    """The disc state at t = 0: the scene's discs with their materials' properties."""
    d, mat = scene.discs, scene.materials
    length = scene.characteristic_length or float(np.mean(d.radius))
    rate = np.zeros((d.count, 4))
    rate[:, :2] = d.velocity
    rate[:, 2] = length * d.angular_velocity
    rate[:, 3] = length * d.strain_rate
    m = d.material
    return DiscState(position=d.center.astype(float).copy(), radius=d.radius.astype(float).copy(),
                     rotation=np.zeros(d.count), strain=d.strain.astype(float).copy(), rate=rate,
                     accel=np.zeros((d.count, 4)), density=mat.density[m], young=mat.young[m],
                     poisson=mat.poisson[m], viscosity=mat.viscosity[m], length=length,
                     material=m.copy(), group=d.group.copy())


def step_terms(scene: ResolvedScene, state: DiscState) -> list:
    """The step-phase terms the scene needs."""
    out = []
    for part in STEP_PARTS:
        for cls in terms_reading(part):
            if cls.phase is not Phase.STEP:
                raise SceneError(f"term {cls.name!r} reads {part!r} but is not a step-phase term")
            term = cls.from_scene(scene, state)
            if term is not None:
                out.append(term)
    for name, _ in scene.terms:   # (scene/build.py checked each: a registered step term reading "terms")
        out.append(get_term(name, f"terms.{name}").from_scene(scene, state))
    return out


def contact_laws(scene: ResolvedScene, state: DiscState) -> list:
    """The contact laws the scene names, in slot order."""
    if scene.contact is None:
        return []
    laws = []
    for slot in SLOTS:
        spec = getattr(scene.contact, slot, None)
        if spec is None:
            continue
        cls = get_term(spec.law, f"contact.{slot}.law")
        if not (isinstance(cls, type) and issubclass(cls, ContactLaw)) or cls.slot != slot:
            kind = f"a {cls.slot} contact law" if issubclass(cls, ContactLaw) else f"a {cls.support.value} term"
            raise SceneError(f"contact.{slot}.law: term {spec.law!r} is {kind}; allowed: a {slot} contact law")
        law = cls.from_scene(scene, state)
        if law is not None:
            law.pair_tables = pair_tables(law, scene)
            laws.append(law)
    return laws


def pair_tables(law, scene: ResolvedScene) -> dict:
    """{parameter: (n_materials, n_materials) table} of the law's values per material pair
    (``contact.pairs``; the law's own value elsewhere); empty when no pair changes the law."""
    n = len(scene.materials.names)
    tables = {}
    for override in scene.contact.pairs:
        a, b = override.materials
        for name, value in law.pair_parameters(override.slots, scene.contact).items():
            table = tables.setdefault(name, np.full((n, n), float(law.params[name])))
            table[a, b] = table[b, a] = value
    return tables


def contact_stage(scene: ResolvedScene, state: DiscState) -> ContactStage | None:
    """The contact stage of the scene's laws, or None when the scene has no contact laws."""
    laws = contact_laws(scene, state)
    if not laws:
        if scene.walls.count:
            raise SceneError("walls: a scene with walls needs contact laws (contact.normal); "
                             "allowed: walls with a contact section")
        return None
    walls = WallSet(scene.walls) if scene.walls.count else None
    bodies = Bodies.of(state, scene.walls, scene.materials)
    return ContactStage(laws, scene.contact.detection, state.radius, walls, bodies)
