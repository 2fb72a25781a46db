"""The registry of potential-energy terms.

Built-in terms are registered on import; plugins register theirs with ``@register``.
"""
from .base import Param, Phase, StateField, Support, Term, outer
from .registry import (ENTRY_POINT_GROUP, get_term, load_entry_points, load_plugin, register,
                       registered_terms, terms_reading)
from . import contact_terms, disc_terms, point_terms  # noqa: F401  (registers the built-ins)
from .contact_terms import (SLOT_LAWS, SLOTS, CohesionLaw, ContactLaw, DampingLaw, HistoryShearLaw, LawInputs,
                            NormalContact, NormalLaw, NormalResponse, RollingLaw, ShearLaw,
                            elastic_plastic_judge)

__all__ = ["ENTRY_POINT_GROUP", "SLOT_LAWS", "SLOTS", "CohesionLaw", "ContactLaw", "DampingLaw", "HistoryShearLaw",
           "LawInputs", "NormalContact", "NormalLaw", "RollingLaw",
           "NormalResponse", "Param", "Phase", "ShearLaw", "StateField", "Support", "Term", "get_term",
           "elastic_plastic_judge", "load_entry_points", "load_plugin", "outer", "register", "registered_terms",
           "terms_reading"]
