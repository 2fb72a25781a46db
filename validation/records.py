"""One validation number: value, reference and its source, relative error, run cost."""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

KEYS = ("case", "quantity", "value", "reference", "source", "rel_error", "wall_s", "steps")


@dataclass
class Record:
    case: str
    quantity: str
    value: float | None
    reference: float | None = None
    source: str = ""            # where the reference comes from ("" = no reference)
    wall_s: float = 0.0         # wall time of the run(s) that produced the value
    steps: int = 0              # time steps of those runs
    variant: str = "baseline"   # which setting was changed from the case's scene
    unit: str = ""
    rel_error: float | None = field(default=None, init=False)

    def __post_init__(self):
        self.rel_error = rel_error(self.value, self.reference)

    def to_dict(self) -> dict:
        d = asdict(self)
        return {**{k: d[k] for k in KEYS}, "variant": self.variant, "unit": self.unit}


def rel_error(value, reference):
    """(value - reference) / |reference|; None without a (non-zero) reference."""
    if value is None or reference is None or reference == 0 or not math.isfinite(value):
        return None
    return (value - reference) / abs(reference)


def fmt_number(v, digits=4) -> str:
    if v is None:
        return "-"
    if isinstance(v, float) and not math.isfinite(v):
        return str(v)
    return f"{v:.{digits}g}"


def table_rows(records) -> list[tuple[str, ...]]:
    rows = []
    for r in records:
        err = "-" if r.rel_error is None else f"{100 * r.rel_error:+.1f} %"
        case = r.case if r.variant == "baseline" else f"{r.case} [{r.variant}]"
        rows.append((case, r.quantity, fmt_number(r.value), fmt_number(r.reference), r.source or "-", err,
                     f"{r.wall_s:.1f}", str(r.steps)))
    return rows


HEADER = ("case", "quantity", "value", "reference", "source", "rel. error", "wall s", "steps")


def format_table(records) -> str:
    """The plain-text table ``ddaframe validate`` prints."""
    rows = [HEADER] + table_rows(records)
    w = [max(len(r[i]) for r in rows) for i in range(len(HEADER))]
    lines = ["  ".join(c.ljust(w[i]) if i < 2 or i == 4 else c.rjust(w[i]) for i, c in enumerate(r))
             for r in rows]
    lines.insert(1, "  ".join("-" * x for x in w))
    return "\n".join(lines)
