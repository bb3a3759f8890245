"""The `Finding`: one generated sentence of the report's findings."""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field

import pandas as pd

__all__ = ["MAX_SENTENCE_WORDS", "Finder", "Finding", "longest_sentence_words", "sentences"]

# A generated sentence has at most this many words (tests/report/test_sentence_length.py);
# a finder that would say more says it in a compact table with one sentence.
MAX_SENTENCE_WORDS = 60
# A sentence ends at . ! or ? before a capital (so "Fig. 5" and "0.5 mm" do not end one).
_SENTENCE_END = re.compile(r"(?<=[.!?])\s+(?=[A-Z(])")


def sentences(text: str) -> list[str]:
    """The sentences of a generated text."""
    return [s for s in _SENTENCE_END.split(text) if s]


def longest_sentence_words(text: str) -> int:
    """The word count of the longest sentence of `text` (0 for an empty one)."""
    return max((len(s.split()) for s in sentences(text)), default=0)


@dataclass(frozen=True)
class Finding:
    """One generated sentence: under which topic, about which output, a warning or not;
    `table` (cells as strings) when the sentence says what a compact table beside it
    shows, instead of listing every group in words; `detail` when the findings list
    says it in short already (the report gives it in its sensitivity section instead)."""

    topic: str
    text: str
    output: str = ""
    warning: bool = False
    table: pd.DataFrame | None = field(default=None, compare=False)
    detail: bool = False


Finder = Callable[[dict, pd.DataFrame, dict[str, pd.DataFrame]], list[Finding]]
