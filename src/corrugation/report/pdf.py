"""The study report as a PDF on A4, typeset by Typst (`templates/report.typ`).

`report_data(content)` turns the report into plain data (strings, table cells, figure
files and widths); the template lays it out: page one opens with the title and the
findings; figures are embedded as vectors (the PDF the figures rule writes beside each
PNG) with their numbered captions below; tables are set in columns with rules, numbers
right-aligned, and continue on the next page with their header repeated. Typst wraps
the text, flows the pages and keeps headings with what follows them.
"""

from __future__ import annotations

import itertools
import json
import logging
import os
import shutil
import struct
import tempfile
from importlib.resources import files
from pathlib import Path

import matplotlib
import typst

from corrugation.report.content import FigureEntry, ReportContent, TableEntry
from corrugation.report.figures import PNG_DPI
from corrugation.study.io import atomic_path

__all__ = [
    "MAX_CELL_CHARS",
    "MAX_FIGURE_HEIGHT_IN",
    "TEXT_WIDTH_IN",
    "figure_source",
    "figure_width_in",
    "png_size",
    "render_pdf",
    "report_data",
    "table_data",
    "write_pdf",
]

TEXT_WIDTH_IN = 210 / 25.4 - 2 * 0.75  # A4 less the template's margins (`margin-x`)
MAX_FIGURE_HEIGHT_IN = 5.6
MIN_FIGURE_WIDTH_SHARE = 0.75
MAX_CELL_CHARS = 48
TEMPLATE = "report.typ"
# The figures' own font (matplotlib's DejaVu), and no system font: the same PDF anywhere.
FONT_DIR = Path(matplotlib.get_data_path()) / "fonts" / "ttf"

log = logging.getLogger(__name__)


def figure_width_in(width_px: int, height_px: int) -> float:
    """A figure's width on the page: its own size (PNG at `PNG_DPI`) brought into
    [`MIN_FIGURE_WIDTH_SHARE`, 1] of the text width, so wide figures span the text and
    one-panel figures are not blown up; then narrowed where it would pass
    `MAX_FIGURE_HEIGHT_IN` tall."""
    native = width_px / PNG_DPI
    width = min(max(native, MIN_FIGURE_WIDTH_SHARE * TEXT_WIDTH_IN), TEXT_WIDTH_IN)
    return min(width, MAX_FIGURE_HEIGHT_IN * width_px / height_px)


def png_size(path: str | os.PathLike) -> tuple[int, int]:
    """(width, height) in pixels, from the PNG's header."""
    with open(path, "rb") as handle:
        head = handle.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG file")
    return struct.unpack(">II", head[16:24])


def figure_source(entry: FigureEntry) -> Path:
    """The file the PDF embeds: the vector PDF beside the PNG, else the PNG itself."""
    vector = entry.png_path.with_suffix(".pdf")
    return vector if vector.is_file() else entry.png_path


def _is_number(cell: str) -> bool:
    try:
        float(cell.replace("−", "-"))
    except ValueError:
        return cell in ("–", "")
    return True


def _cut(cell: str) -> str:
    return cell if len(cell) <= MAX_CELL_CHARS else cell[: MAX_CELL_CHARS - 1] + "…"


def table_data(number: int, entry: TableEntry) -> dict:
    """A table as the template sets it: header, rows of cut cells, which columns hold
    numbers (right-aligned)."""
    frame = entry.frame.astype(str)
    rows = [[_cut(cell) for cell in row] for row in frame.itertuples(index=False)]
    columns = list(zip(*rows, strict=True)) if rows else [()] * frame.shape[1]
    return {
        "key": entry.key,
        "number": number,
        "title": entry.title,
        "note": entry.note,
        "header": [str(c) for c in frame.columns],
        "rows": rows,
        "numeric": [bool(col) and all(map(_is_number, col)) for col in columns],
    }


def _figure_data(number: int, entry: FigureEntry) -> dict:
    return {
        "name": entry.name,
        "number": number,
        "title": entry.title,
        "caption": entry.caption,
        "path": f"figures/{entry.name}{figure_source(entry).suffix}",
        "width_in": figure_width_in(*png_size(entry.png_path)),
    }


def _finding_data(finding) -> dict:
    """A finding's sentence, whether it warns, and its compact table (or None)."""
    table = None
    if finding.table is not None:
        frame = finding.table.astype(str)
        rows = [[_cut(cell) for cell in row] for row in frame.itertuples(index=False)]
        columns = list(zip(*rows, strict=True)) if rows else [()] * frame.shape[1]
        table = {
            "header": [str(c) for c in frame.columns],
            "rows": rows,
            "numeric": [bool(col) and all(map(_is_number, col)) for col in columns],
        }
    return {"text": finding.text, "warning": finding.warning, "table": table}


def _meta(content: ReportContent) -> str:
    runs = content.summary.frame
    unique = runs[runs["design"] == "all (unique runs)"]
    counts = ""
    if not unique.empty:
        counts = f" · {unique['runs'].iloc[0]} runs, {unique['failed'].iloc[0]} failed"
    return (
        f"model {content.model} · generated {content.generated_utc}{counts} · "
        f"{len(content.figures)} figures · {len(content.tables)} analysis tables"
    )


def report_data(content: ReportContent) -> dict:
    """Everything the template shows, as JSON-ready data, tables numbered in reading
    order: runs, failed runs, the analysis tables, seeds and versions."""
    title = f"Corrugation study {content.study}"
    numbers = itertools.count(1)
    summary = table_data(next(numbers), content.summary)
    failed = None
    if content.n_failed:
        entry = content.failed_runs
        note = f"Cells are cut at {MAX_CELL_CHARS} characters; the HTML report shows them whole."
        failed = table_data(next(numbers), TableEntry(entry.key, entry.title, entry.frame, note))
    tables = [table_data(next(numbers), entry) for entry in content.tables]
    appendix = [
        table_data(next(numbers), entry)
        for entry in (content.seeds, content.versions)
        if entry is not None and not entry.frame.empty
    ]
    return {
        "title": title,
        "meta": _meta(content),
        "footer": f"{title} · {content.generated_utc}",
        "findings": [
            {"title": topic, "items": [_finding_data(f) for f in items]}
            for topic, items in content.findings_by_topic()
        ],
        "rules": content.findings_rules(),
        "summary": summary,
        "failed_runs": failed,
        "figures": [_figure_data(k, f) for k, f in enumerate(content.figures, start=1)],
        "tables": tables,
        "config": content.config_yaml,
        "appendix": appendix,
    }


def render_pdf(content: ReportContent) -> bytes:
    """The report's PDF: the template, its data and the figures in a scratch folder
    (Typst reads files under its root only), compiled with the bundled fonts."""
    with tempfile.TemporaryDirectory(prefix="report-pdf-") as scratch:
        root = Path(scratch)
        (root / "figures").mkdir()
        for entry in content.figures:
            source = figure_source(entry)
            shutil.copyfile(source, root / "figures" / f"{entry.name}{source.suffix}")
        template = files("corrugation.report") / "templates" / TEMPLATE
        (root / TEMPLATE).write_text(template.read_text(encoding="utf-8"), encoding="utf-8")
        data = json.dumps(report_data(content), ensure_ascii=False)
        (root / "content.json").write_text(data, encoding="utf-8")
        pdf, warnings = typst.compile_with_warnings(
            str(root / TEMPLATE),
            root=str(root),
            font_paths=[str(FONT_DIR)],
            ignore_system_fonts=True,
        )
    for warning in warnings:
        log.warning("Typst: %s", warning.message)
    return pdf


def write_pdf(content: ReportContent, path: str | os.PathLike) -> None:
    """Write the report's PDF to `path` atomically."""
    pdf = render_pdf(content)
    with atomic_path(path) as tmp:
        tmp.write_bytes(pdf)
