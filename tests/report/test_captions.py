"""The `snakemake --report` captions describe every figure and table the rules flag."""

from __future__ import annotations

import html
import re
from pathlib import Path

import jinja2
from docutils.core import publish_parts

from corrugation.report.figures import FIGURE_KINDS

REPORT_DIR = Path(__file__).resolve().parents[2] / "workflow" / "report"


class _Job:
    def __init__(self, **wildcards):
        self.wildcards = type("Wildcards", (), wildcards)
        self.config = {"study": "demo"}


def render(caption: str, **wildcards) -> str:
    """The caption as Snakemake renders it: Jinja with `snakemake`, then reStructuredText."""
    text = jinja2.Template((REPORT_DIR / caption).read_text()).render(snakemake=_Job(**wildcards))
    body = publish_parts(text, writer="html")["body"]
    return html.unescape(re.sub(r"<[^>]+>", "", body))


def _words(text: str) -> str:
    return " ".join(text.split())


def test_every_figure_kind_has_its_caption():
    for kind, (title, caption) in FIGURE_KINDS.items():
        name = kind + "speed_kmh" if kind.endswith("_") else kind
        text = _words(render("figures.rst", figure=name))
        assert text.startswith(title), kind
        assert _words(caption) in text, kind


def test_every_report_table_has_its_caption():
    keys = [
        "run_statistics",
        "failed_runs",
        "sobol",
        "sobol_s2",
        "morris",
        "critical_speed",
        "critical_speed_fit",
        "variance_share",
        "calibration_summary",
        "calibration_targets",
        "calibration_parameters",
        "calibration_best",
        "seeds",
        "versions",
    ]
    for key in keys:
        assert f"Table {key}." not in render("tables.rst", table=key), key


def test_report_caption_names_the_study():
    assert "demo" in render("report.rst")
