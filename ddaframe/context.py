"""What a term sees while it builds its blocks: the state and the step's settings."""
from __future__ import annotations

from dataclasses import dataclass

from .state import DiscState


@dataclass
class StepContext:
    discs: DiscState
    dt: float
    beta: float = 0.5      # Newmark beta of the integrator
    gamma: float = 1.0     # Newmark gamma
    contacts: object | None = None   # contact.contacts.Contacts, shared by all contact laws
    policy: str = "open_close"

    @property
    def length(self) -> float:
        return self.discs.length
