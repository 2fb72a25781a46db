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
    time: float = 0.0      # simulated time at the start of the step (s)
    step: int = 0          # steps completed before this one (0: the first step, or the initial state)
    alpha_m: float = 0.0   # Bossak's alpha_m of the integrator (0: Newmark)

    @property
    def length(self) -> float:
        return self.discs.length
