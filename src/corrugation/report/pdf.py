"""The study report as a PDF (matplotlib's PdfPages): the HTML report's content on A4.

Page order: title and run statistics, failed runs, one page per figure with its caption,
the analysis tables, the configuration, seeds and versions. Tables are set in monospace
type, scaled down to fit the page width and continued over as many pages as they need.
"""

from __future__ import annotations

import os
import textwrap

import matplotlib.image as mpimg
from matplotlib.backends.backend_pdf import PdfPages
from matplotlib.figure import Figure

from corrugation.report.content import FigureEntry, ReportContent, TableEntry
from corrugation.study.io import atomic_path

__all__ = ["A4_IN", "table_lines", "write_pdf"]

A4_IN = (8.27, 11.69)
MARGIN_IN = 0.6
LINES_PER_PAGE = 88
MAX_FONT_PT = 7.5
CHAR_WIDTH_EM = 0.61  # DejaVu Sans Mono advance width per point of size
MAX_CELL_CHARS = 70


def _page() -> Figure:
    return Figure(figsize=A4_IN)


def _font_size_pt(lines: list[str]) -> float:
    """The largest size up to `MAX_FONT_PT` at which the longest line fits the width."""
    width_pt = (A4_IN[0] - 2 * MARGIN_IN) * 72.0
    longest = max((len(line) for line in lines), default=1)
    return min(MAX_FONT_PT, width_pt / (CHAR_WIDTH_EM * max(longest, 1)))


def table_lines(entry: TableEntry) -> list[str]:
    """The table as fixed-width text lines, long cells cut to `MAX_CELL_CHARS`."""
    if entry.frame.empty:
        return ["(none)"]
    frame = entry.frame.map(
        lambda s: s if len(s) <= MAX_CELL_CHARS else s[: MAX_CELL_CHARS - 1] + "…"
    )
    return frame.to_string(index=False).splitlines()


def _text_pages(pdf: PdfPages, title: str, lines: list[str], note: str = "") -> None:
    """Monospace `lines` under `title`, as many pages as they take."""
    size = _font_size_pt(lines)
    chunks = [lines[i : i + LINES_PER_PAGE] for i in range(0, max(len(lines), 1), LINES_PER_PAGE)]
    for number, chunk in enumerate(chunks, start=1):
        page = _page()
        heading = title if number == 1 else f"{title} (continued, page {number})"
        page.text(
            MARGIN_IN / A4_IN[0],
            1 - MARGIN_IN / A4_IN[1],
            heading,
            fontsize=12,
            weight="bold",
            va="top",
        )
        top = 1 - (MARGIN_IN + 0.45) / A4_IN[1]
        if note and number == 1:
            wrapped = textwrap.fill(note, 110)
            page.text(MARGIN_IN / A4_IN[0], top, wrapped, fontsize=8, va="top", color="#444")
            top -= (0.18 * (wrapped.count("\n") + 1) + 0.15) / A4_IN[1]
        page.text(
            MARGIN_IN / A4_IN[0],
            top,
            "\n".join(chunk),
            family="monospace",
            fontsize=size,
            va="top",
            linespacing=1.25,
        )
        pdf.savefig(page)


def _title_page(pdf: PdfPages, content: ReportContent) -> None:
    lines = [
        f"model: {content.model}",
        f"generated: {content.generated_utc}",
        f"failed runs: {content.n_failed}",
        f"figures: {len(content.figures)}, analysis tables: {len(content.tables)}",
        "",
        content.summary.title,
        *table_lines(content.summary),
    ]
    _text_pages(pdf, f"Corrugation study {content.study}", lines, content.summary.note)


def _figure_page(pdf: PdfPages, number: int, entry: FigureEntry) -> None:
    page = _page()
    page.text(
        MARGIN_IN / A4_IN[0],
        1 - MARGIN_IN / A4_IN[1],
        f"Figure {number}. {entry.title}",
        fontsize=12,
        weight="bold",
        va="top",
    )
    image = mpimg.imread(entry.png_path)
    height, width = image.shape[:2]
    box_w = 1 - 2 * MARGIN_IN / A4_IN[0]
    box_h = min(box_w * A4_IN[0] * height / width / A4_IN[1], 0.7)
    box_w = box_h * A4_IN[1] * width / height / A4_IN[0]
    top = 1 - (MARGIN_IN + 0.5) / A4_IN[1]
    ax = page.add_axes((0.5 - box_w / 2, top - box_h, box_w, box_h))
    ax.imshow(image, interpolation="antialiased")
    ax.set_axis_off()
    caption = textwrap.fill(f"{entry.caption} (file {entry.name}.png / .svg / .pdf)", 105)
    page.text(MARGIN_IN / A4_IN[0], top - box_h - 0.02, caption, fontsize=8.5, va="top")
    pdf.savefig(page)


def write_pdf(content: ReportContent, path: str | os.PathLike) -> None:
    """Write the report's PDF to `path` atomically."""
    with atomic_path(path) as tmp:
        metadata = {"Title": f"Corrugation study {content.study}", "CreationDate": None}
        with PdfPages(tmp, metadata=metadata) as pdf:
            _title_page(pdf, content)
            failed = content.failed_runs
            note = (
                f"{content.n_failed} run(s) failed; cells cut at {MAX_CELL_CHARS} characters "
                "(the HTML report shows them whole)."
                if content.n_failed
                else "No run failed."
            )
            _text_pages(pdf, failed.title, table_lines(failed), note)
            for number, entry in enumerate(content.figures, start=1):
                _figure_page(pdf, number, entry)
            for entry in content.tables:
                _text_pages(pdf, entry.title, table_lines(entry), entry.note)
            _text_pages(pdf, "Configuration", content.config_yaml.splitlines())
            seeds = table_lines(content.seeds) if content.seeds is not None else []
            versions = table_lines(content.versions) if content.versions is not None else []
            _text_pages(pdf, "Seeds and versions", [*seeds, "", *versions])
