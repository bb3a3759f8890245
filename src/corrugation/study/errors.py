"""The error a refused config raises, and how its messages quote a value."""

from __future__ import annotations

__all__ = ["ConfigError", "short"]


class ConfigError(ValueError):
    """A config that the pipeline refuses; the message names the key, value and allowed."""


def short(value, limit: int = 80) -> str:
    """`repr(value)`, cut to `limit` characters for a one-line message."""
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."
