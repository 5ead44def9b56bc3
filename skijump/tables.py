"""Plain-text tables for people: every numeric column carries its unit in the header."""

import math
from collections.abc import Sequence
from dataclasses import dataclass

from aircraft.vocabulary import decimals


def unsigned_zero(text: str) -> str:
    """A formatted number without a signed zero: one that rounds to zero (-0, -0.00, -1e-300 to 2 decimals) is
    shown without its minus sign."""
    return text.lstrip("-") if text.startswith("-") and not any(ch in "123456789" for ch in text) else text


def num(value: float, spec: str = "g") -> str:
    """``format(value, spec)`` for people: never a signed zero (``unsigned_zero``)."""
    return unsigned_zero(format(value, spec))


@dataclass(frozen=True)
class Column:
    """A column of ``row[key]`` under ``header``; numbers shown with ``fmt``, by default the vocabulary's decimals
    for the key's unit (``aircraft.vocabulary.decimals``: one format per quantity in every table)."""

    key: str
    header: str
    fmt: str | None = None

    def cell(self, row: dict) -> str:
        value = row.get(self.key)
        if value is None or (isinstance(value, float) and math.isnan(value)):
            return "-"
        if isinstance(value, bool):
            return "yes" if value else "no"
        if isinstance(value, str):
            return value
        spec = self.fmt or decimals(self.key)
        text = unsigned_zero(spec.format(value))
        # a signed format shows a zero as +0.00 whichever side it rounds from (not 0.00 beside +0.00)
        return "+" + text if "{:+" in spec and text[0].isdigit() else text


def format_table(rows: Sequence[dict], columns: Sequence[Column]) -> str:
    cells = [[c.header for c in columns]] + [[c.cell(r) for c in columns] for r in rows]
    widths = [max(len(line[i]) for line in cells) for i in range(len(columns))]

    def line(values):
        first = values[0].ljust(widths[0])
        return "  ".join([first] + [v.rjust(w) for v, w in zip(values[1:], widths[1:], strict=True)]).rstrip()

    out = [line(cells[0]), "  ".join("-" * w for w in widths)]
    out += [line(r) for r in cells[1:]]
    return "\n".join(out)
