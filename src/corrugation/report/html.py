"""The study report as one self-contained HTML file: figures embedded as base64 PNG."""

from __future__ import annotations

import base64
import os

import jinja2

from corrugation.report.content import ReportContent
from corrugation.study.io import atomic_path

__all__ = ["render_html", "write_html"]

_ENV = jinja2.Environment(
    loader=jinja2.PackageLoader("corrugation.report", "templates"),
    autoescape=jinja2.select_autoescape(["html", "j2"]),
    undefined=jinja2.StrictUndefined,
    trim_blocks=True,
    lstrip_blocks=True,
)


def _png_base64(path: os.PathLike) -> str:
    with open(path, "rb") as handle:
        return base64.b64encode(handle.read()).decode("ascii")


def render_html(content: ReportContent) -> str:
    """The report's HTML text; needs nothing beside it to display."""
    images = {f.name: _png_base64(f.png_path) for f in content.figures}
    return _ENV.get_template("report.html.j2").render(c=content, images=images)


def write_html(content: ReportContent, path: str | os.PathLike) -> None:
    """Render `content` and write it to `path` atomically."""
    text = render_html(content)
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
