"""Words and numbers for the findings: quantity names with their units, lists, sizes."""

from __future__ import annotations

import numpy as np

from corrugation.report.figures import quantity_words

__all__ = ["against", "chains", "fmt", "join", "name", "ordinal", "percent", "plus_minus",
           "sentence", "unit", "with_unit"]  # fmt: skip


def name(quantity: str) -> str:
    """What a sentence calls a quantity: `"train speed v"`, `"supports stiffness"`."""
    return quantity_words(quantity)[0]


def unit(quantity: str) -> str:
    """The quantity's unit, or "" where it has none."""
    symbol = quantity_words(quantity)[1]
    return "" if symbol in ("–", "share of runs") else symbol


def with_unit(value: str, quantity: str) -> str:
    symbol = unit(quantity)
    return f"{value} {symbol}" if symbol else value


def sentence(text: str) -> str:
    """Capitalise the first word unless it is a symbol (`x1`, `λ`)."""
    first = text.split(" ", 1)[0]
    if len(first) > 2 and first.isalpha():
        return text[0].upper() + text[1:]
    return text


def join(items: list[str]) -> str:
    if len(items) <= 2:
        return " and ".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


def fmt(value: float | str) -> str:
    """`value` to four significant figures: 0.5, 14.88, 100 (a string as it is: the
    level of a string-valued factor or a variant's name)."""
    if isinstance(value, str):
        return value
    return f"{value:.4g}" if np.isfinite(value) else "–"


def plus_minus(value: float, conf: float) -> str:
    return f"{value:.2f} ± {conf:.2f}"


def against(value: float, threshold: float, decimals: int = 3) -> str:
    """`value` to `decimals` decimals, or as many more as it takes for the printed number
    to fall on the same side of `threshold` as `value` (0.8996 against 0.9: "0.8996",
    never "0.900 < 0.9"): for a verdict that turns on the threshold."""
    side = np.sign(value - threshold)
    for places in range(decimals, 10):
        text = f"{value:.{places}f}"
        if np.sign(float(text) - threshold) == side:
            return text
    return repr(float(value))


def ordinal(position: int) -> str:
    """`first`, `second`, … (`11th` beyond the tenth)."""
    words = ("first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth",
             "ninth", "tenth")  # fmt: skip
    return words[position - 1] if 1 <= position <= len(words) else f"{position}th"


def percent(part: int, whole: int) -> str:
    if not whole:
        return "–"
    share = 100.0 * part / whole
    return f"{share:.1f} %" if share < 1 else f"{share:.0f} %"


def chains(pairs) -> list[list]:
    """Neighbour pairs `(a, b), (b, c), (d, e)` joined where they share an end:
    `[[a, b, c], [d, e]]` (a ranking's overlapping neighbours, read as runs)."""
    out: list[list] = []
    for a, b in pairs:
        if out and out[-1][-1] == a:
            out[-1].append(b)
        else:
            out.append([a, b])
    return out
