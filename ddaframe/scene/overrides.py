"""Changes to a scene mapping addressed by dotted paths ("contact.normal.stiffness")."""
from __future__ import annotations

import copy


def with_changes(scene: dict, changes: dict) -> dict:
    """A deep copy of ``scene`` with ``changes`` applied; keys are dotted paths
    ("contact.normal.stiffness", "materials.medium.young", "discs.0.radius"), list items
    by index; a value None deletes the key."""
    out = copy.deepcopy(scene)
    for path, value in changes.items():
        *head, last = path.split(".")
        node = out
        for k in head:
            node = node[int(k)] if isinstance(node, list) else node.setdefault(k, {})
        if value is None:
            node.pop(last, None)
        elif isinstance(node, list):
            node[int(last)] = value
        else:
            node[last] = value
    return out
