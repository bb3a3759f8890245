"""The `Finding`: one generated sentence of the report's findings."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import pandas as pd

__all__ = ["Finder", "Finding"]


@dataclass(frozen=True)
class Finding:
    """One generated sentence: under which topic, about which output, a warning or not."""

    topic: str
    text: str
    output: str = ""
    warning: bool = False


Finder = Callable[[dict, pd.DataFrame, dict[str, pd.DataFrame]], list[Finding]]
