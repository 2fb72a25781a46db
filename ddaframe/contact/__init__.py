"""Contact detection, geometry shared by all contact laws, and contact state."""
from .contacts import Contacts
from .detection import candidate_pairs
from .geometry import ContactGeometry, contact_geometry
from .state import ContactState

__all__ = ["Contacts", "ContactGeometry", "ContactState", "candidate_pairs", "contact_geometry"]
