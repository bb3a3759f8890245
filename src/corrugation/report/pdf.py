"""The study report as a PDF on A4, typeset with matplotlib (`PdfPages`).

`layout(content)` turns the report into `Block`s (headings, paragraphs, figures with
their captions, tables) and flows them down the pages; `write_pdf` draws each page.
Page one opens with the title and the findings. Figures span the text width (one-panel
figures at least 3/4 of it, none taller than `MAX_FIGURE_HEIGHT_IN`) with their numbered
captions below; tables are set in columns with
rules, numbers right-aligned, and continue on the next page with their header repeated.
Text is wrapped by measuring the words in the font it is set in.
"""

from __future__ import annotations

import functools
import os
from collections.abc import Callable
from dataclasses import dataclass, field

import matplotlib.image as mpimg
import numpy as np
from matplotlib.backends.backend_pdf import PdfPages
from matplotlib.figure import Figure
from matplotlib.font_manager import FontProperties
from matplotlib.lines import Line2D
from matplotlib.textpath import TextToPath

from corrugation.report.content import FigureEntry, ReportContent, TableEntry
from corrugation.report.figures import PNG_DPI
from corrugation.study.io import atomic_path

__all__ = [
    "A4_IN",
    "TEXT_WIDTH_IN",
    "Block",
    "Page",
    "draw_page",
    "figure_block",
    "figure_width_in",
    "flow",
    "layout",
    "table_block",
    "table_lines",
    "text_width_pt",
    "wrap",
    "write_pdf",
]

A4_IN = (8.27, 11.69)
MARGIN_IN = 0.75
TOP_IN = 0.7
BOTTOM_IN = 0.85  # room for the footer
TEXT_WIDTH_IN = A4_IN[0] - 2 * MARGIN_IN
TEXT_BOTTOM_IN = A4_IN[1] - BOTTOM_IN
MAX_FIGURE_HEIGHT_IN = 5.6
MIN_FIGURE_WIDTH_SHARE = 0.75
BODY_PT = 9.0
SMALL_PT = 8.0
TABLE_PT = 7.5
MIN_TABLE_PT = 5.5
CODE_PT = 7.0
LEADING = 1.32  # line height per point of type size
CELL_PAD_PT = 10.0
MAX_CELL_CHARS = 48
MIN_TABLE_ROWS = 3  # a table starts on a new page rather than with fewer rows
INK = "#222222"
GREY = "#555555"
RULE = "#444444"
WARN = "#a31515"

_TO_PATH = TextToPath()


@functools.lru_cache(maxsize=8192)
def text_width_pt(text: str, size: float, weight: str = "normal", family: str = "sans-serif"):
    """The width of `text` set in the report's font at `size` points, in points."""
    prop = FontProperties(size=size, weight=weight, family=family)
    return _TO_PATH.get_text_width_height_descent(text, prop, ismath=False)[0]


def wrap(text: str, width_in: float, size: float, weight: str = "normal") -> list[str]:
    """`text` broken into lines no wider than `width_in` when set at `size` points."""
    limit = width_in * 72.0
    lines, line = [], ""
    for word in text.split():
        candidate = f"{line} {word}" if line else word
        if line and text_width_pt(candidate, size, weight) > limit:
            lines.append(line)
            line = word
        else:
            line = candidate
    return [*lines, line] if line else lines


def _line_in(size: float) -> float:
    return size * LEADING / 72.0


def _fx(x_in: float) -> float:
    return x_in / A4_IN[0]


def _fy(y_in: float) -> float:
    return 1.0 - y_in / A4_IN[1]


def _text(page: Figure, x_in: float, y_in: float, text: str, size: float, **style) -> None:
    """One line with its top at `y_in` inches from the page's top."""
    page.text(_fx(x_in), _fy(y_in), text, fontsize=size, va="top", parse_math=False, **style)


@dataclass
class Block:
    """A piece of the report as tall as `height_in`, drawn by `draw(page, top_in)`.

    `split(available_in)` (tables and code) returns the part that fits and the rest.
    """

    kind: str
    height_in: float
    draw: Callable[[Figure, float], None]
    name: str = ""
    width_in: float = TEXT_WIDTH_IN
    space_before_in: float = 0.0
    keep_with_next: bool = False
    split: Callable[[float], tuple[Block | None, Block | None]] | None = None


@dataclass
class Page:
    blocks: list[tuple[float, Block]] = field(default_factory=list)

    def kinds(self) -> list[str]:
        return [block.kind for _, block in self.blocks]

    def names(self) -> list[str]:
        return [block.name for _, block in self.blocks]


# --- blocks ----------------------------------------------------------------------------------


def _lines_block(
    kind: str,
    lines: list[str],
    size: float,
    *,
    indent_in: float = 0.0,
    name: str = "",
    space_before_in: float = 0.0,
    keep_with_next: bool = False,
    **style,
) -> Block:
    def draw(page: Figure, top: float) -> None:
        for k, line in enumerate(lines):
            _text(page, MARGIN_IN + indent_in, top + k * _line_in(size), line, size, **style)

    return Block(
        kind,
        len(lines) * _line_in(size),
        draw,
        name=name,
        space_before_in=space_before_in,
        keep_with_next=keep_with_next,
    )


def heading(text: str, size: float = 12.5, name: str = "", space_before_in=0.22) -> Block:
    return _lines_block(
        "heading",
        wrap(text, TEXT_WIDTH_IN, size, "bold"),
        size,
        weight="bold",
        color=INK,
        name=name,
        space_before_in=space_before_in,
        keep_with_next=True,
    )


def paragraph(
    text: str, size: float = BODY_PT, name: str = "", space_before_in: float = 0.04, **style
) -> Block:
    style.setdefault("color", INK)
    return _lines_block(
        "text",
        wrap(text, TEXT_WIDTH_IN, size),
        size,
        name=name,
        space_before_in=space_before_in,
        **style,
    )


def bullet(text: str, warning: bool = False, name: str = "findings") -> Block:
    """A finding: a bullet with a hanging indent; warnings in red behind a bar."""
    indent = 0.16
    lines = wrap(f"Warning: {text}" if warning else text, TEXT_WIDTH_IN - indent, BODY_PT)
    color = WARN if warning else INK
    inner = _lines_block("finding", lines, BODY_PT, indent_in=indent, color=color)

    def draw(page: Figure, top: float) -> None:
        inner.draw(page, top)
        if warning:
            y0, y1 = _fy(top + 0.01), _fy(top + inner.height_in - 0.02)
            x = _fx(MARGIN_IN + 0.04)
            page.add_artist(
                Line2D([x, x], [y0, y1], color=WARN, linewidth=2.2, transform=page.transFigure)
            )
        else:
            _text(page, MARGIN_IN + 0.03, top, "•", BODY_PT, color=INK)

    return Block("finding", inner.height_in, draw, name=name, space_before_in=0.05)


def _rule(page: Figure, y_in: float, x0_in: float, x1_in: float, width: float) -> None:
    page.add_artist(
        Line2D(
            [_fx(x0_in), _fx(x1_in)],
            [_fy(y_in), _fy(y_in)],
            color=RULE,
            linewidth=width,
            transform=page.transFigure,
        )
    )


def figure_width_in(width_px: int, height_px: int) -> float:
    """A figure's width on the page: its own size (PNG at `PNG_DPI`) brought into
    [`MIN_FIGURE_WIDTH_SHARE`, 1] of the text width, so wide figures span the text and
    one-panel figures are not blown up; then narrowed where it would pass
    `MAX_FIGURE_HEIGHT_IN` tall."""
    native = width_px / PNG_DPI
    width = float(np.clip(native, MIN_FIGURE_WIDTH_SHARE * TEXT_WIDTH_IN, TEXT_WIDTH_IN))
    return min(width, MAX_FIGURE_HEIGHT_IN * width_px / height_px)


def figure_block(number: int, entry: FigureEntry) -> Block:
    """The figure (`figure_width_in`), centred, with its numbered title and caption below."""
    image = mpimg.imread(entry.png_path)
    height_px, width_px = image.shape[:2]
    width = figure_width_in(width_px, height_px)
    height = width * height_px / width_px
    caption = f"Figure {number}. {entry.title}. {entry.caption}"
    lines = wrap(caption, TEXT_WIDTH_IN, SMALL_PT)
    gap = 0.08

    def draw(page: Figure, top: float) -> None:
        left = MARGIN_IN + (TEXT_WIDTH_IN - width) / 2
        ax = page.add_axes((_fx(left), _fy(top + height), width / A4_IN[0], height / A4_IN[1]))
        ax.imshow(image, interpolation="none")
        ax.set_axis_off()
        for k, line in enumerate(lines):
            y = top + height + gap + k * _line_in(SMALL_PT)
            _text(page, MARGIN_IN, y, line, SMALL_PT, color=INK)

    total = height + gap + len(lines) * _line_in(SMALL_PT)
    return Block("figure", total, draw, name=entry.name, width_in=width, space_before_in=0.25)


def _is_numeric(column: list[str]) -> bool:
    def number(cell: str) -> bool:
        try:
            float(cell.replace("−", "-"))
        except ValueError:
            return cell in ("–", "")
        return True

    return all(number(cell) for cell in column)


def _cut(cell: str) -> str:
    return cell if len(cell) <= MAX_CELL_CHARS else cell[: MAX_CELL_CHARS - 1] + "…"


def _table_geometry(header: list[str], rows: list[list[str]]) -> tuple[float, list[float]]:
    """The type size (≤ `TABLE_PT`) at which the columns fit the text width, and their
    widths in inches at that size."""
    for size in np.arange(TABLE_PT, MIN_TABLE_PT - 1e-9, -0.25):
        widths = []
        for j, title in enumerate(header):
            cells = [text_width_pt(row[j], size) for row in rows]
            bold = 1.1 * text_width_pt(title, size, "bold")  # bold type runs wider
            widths.append((max([bold, *cells]) + CELL_PAD_PT) / 72)
        if sum(widths) <= TEXT_WIDTH_IN or size - 0.25 < MIN_TABLE_PT:
            return float(size), widths
    raise AssertionError("unreachable")


def table_block(number: int, entry: TableEntry) -> Block:
    """The table under its numbered title and note, as one block that splits by rows."""
    frame = entry.frame.astype(str)
    header = [str(c) for c in frame.columns]
    rows = [[_cut(cell) for cell in row] for row in frame.itertuples(index=False)]
    size, widths = _table_geometry(header, rows or [[""] * len(header)])
    numeric = [_is_numeric([row[j] for row in rows]) and rows for j in range(len(header))]
    row_in = _line_in(size) * 1.08
    scale = min(1.0, TEXT_WIDTH_IN / sum(widths)) if widths else 1.0
    widths = [w * scale for w in widths]
    title = f"Table {number}. {entry.title}."
    caption = f"{title} {entry.note}" if entry.note else title

    def chunk(start: int, continued: bool) -> Callable[[float], tuple]:
        text = f"Table {number} (continued)." if continued else caption
        lines = wrap(text, TEXT_WIDTH_IN, SMALL_PT)
        top_h = len(lines) * _line_in(SMALL_PT) + 0.06

        def block_for(stop: int) -> Block:
            def draw(page: Figure, top: float) -> None:
                for k, line in enumerate(lines):
                    _text(page, MARGIN_IN, top + k * _line_in(SMALL_PT), line, SMALL_PT)
                y = top + top_h
                right = MARGIN_IN + sum(widths)
                _rule(page, y, MARGIN_IN, right, 0.9)
                _row(page, y + 0.03, header, size, "bold")
                y += row_in + 0.03
                _rule(page, y, MARGIN_IN, right, 0.5)
                for k, row in enumerate(rows[start:stop]):
                    _row(page, y + 0.03 + k * row_in, row, size, "normal")
                _rule(page, y + 0.06 + (stop - start) * row_in, MARGIN_IN, right, 0.9)
                if not rows:
                    _text(page, MARGIN_IN, y + 0.03, "(none)", size, color=GREY)

            n = max(stop - start, 1)
            height = top_h + row_in + 0.12 + n * row_in
            return Block("table", height, draw, name=entry.key, space_before_in=0.22)

        def split(available: float):
            fits = int((available - top_h - row_in - 0.12) / row_in)
            remaining = len(rows) - start
            if fits >= remaining:
                return block_for(len(rows)), None
            if fits < min(MIN_TABLE_ROWS, remaining):
                return None, _chunk_block(start, continued)
            stop = start + fits
            return block_for(stop), _chunk_block(stop, True)

        return split, block_for

    def _row(page: Figure, y: float, cells: list[str], size_pt: float, weight: str) -> None:
        x = MARGIN_IN
        for j, cell in enumerate(cells):
            if numeric[j]:
                _text(
                    page,
                    x + widths[j] - CELL_PAD_PT / 144,
                    y,
                    cell,
                    size_pt,
                    ha="right",
                    weight=weight,
                )
            else:
                _text(page, x + CELL_PAD_PT / 144, y, cell, size_pt, weight=weight)
            x += widths[j]

    def _chunk_block(start: int, continued: bool) -> Block:
        split, block_for = chunk(start, continued)
        whole = block_for(len(rows))
        whole.split = split
        return whole

    return _chunk_block(0, False)


def code_block(title: str, lines: list[str], name: str) -> list[Block]:
    """Monospace lines (the configuration), one block per line group that fits a page."""
    blocks = [heading(title, name=name)]
    line_in = _line_in(CODE_PT)
    for start in range(0, len(lines), 10):
        group = lines[start : start + 10]

        def draw(page: Figure, top: float, group=group) -> None:
            for k, line in enumerate(group):
                _text(page, MARGIN_IN, top + k * line_in, line, CODE_PT, family="monospace")

        blocks.append(Block("code", len(group) * line_in, draw, name=name))
    return blocks


def table_lines(entry: TableEntry) -> list[str]:
    """The table as fixed-width text lines (for logs), long cells cut to `MAX_CELL_CHARS`."""
    if entry.frame.empty:
        return ["(none)"]
    return entry.frame.map(_cut).to_string(index=False).splitlines()


# --- the report ------------------------------------------------------------------------------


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


def report_blocks(content: ReportContent) -> list[Block]:
    """The report's blocks in reading order: title and findings first."""
    blocks = [
        _lines_block(
            "title",
            wrap(f"Corrugation study {content.study}", TEXT_WIDTH_IN, 17, "bold"),
            17,
            weight="bold",
            name="title",
        ),
        paragraph(_meta(content), SMALL_PT, color=GREY, name="title"),
        heading("Findings", 14, name="findings", space_before_in=0.25),
    ]
    grouped = content.findings_by_topic()
    if not grouped:
        blocks.append(paragraph("This study has no analysis to report.", name="findings"))
    for title, items in grouped:
        blocks.append(heading(title, 10.5, name="findings", space_before_in=0.14))
        blocks += [bullet(f.text, f.warning) for f in items]
    if content.findings_rules():
        blocks.append(paragraph(content.findings_rules(), 7.5, "findings", 0.16, color=GREY))
    number = 1
    blocks.append(heading("Runs", name="runs", space_before_in=0.35))
    blocks.append(table_block(number, content.summary))
    number += 1
    blocks.append(heading("Failed runs", name="failed_runs"))
    if content.n_failed:
        note = f"Cells are cut at {MAX_CELL_CHARS} characters; the HTML report shows them whole."
        failed = TableEntry(
            content.failed_runs.key, content.failed_runs.title, content.failed_runs.frame, note
        )
        blocks.append(table_block(number, failed))
        number += 1
    else:
        blocks.append(paragraph("No run failed.", name="failed_runs"))
    if content.figures:
        blocks.append(heading("Figures", name="figures", space_before_in=0.35))
    for k, entry in enumerate(content.figures, start=1):
        blocks.append(figure_block(k, entry))
    if content.tables:
        blocks.append(heading("Analysis tables", name="tables", space_before_in=0.35))
    for entry in content.tables:
        blocks.append(table_block(number, entry))
        number += 1
    blocks += code_block("Configuration", content.config_yaml.splitlines(), "config")
    for entry in (content.seeds, content.versions):
        if entry is not None and not entry.frame.empty:
            blocks.append(heading(entry.title, name=entry.key))
            blocks.append(table_block(number, entry))
            number += 1
    return blocks


def flow(blocks: list[Block]) -> list[Page]:
    """Blocks down the pages: a block that does not fit starts the next page (a table
    splits by rows first); a heading is never the last thing on a page."""
    pages, y = [Page()], TOP_IN
    queue = list(blocks)
    while queue:
        block = queue.pop(0)
        first = not pages[-1].blocks
        space = 0.0 if first else block.space_before_in
        available = TEXT_BOTTOM_IN - y - space
        need = block.height_in
        if block.keep_with_next and queue:
            need += min(queue[0].height_in, 0.6) + queue[0].space_before_in
        if need <= available or (first and block.split is None):
            pages[-1].blocks.append((y + space, block))
            y += space + block.height_in
            continue
        if block.split is None:
            queue.insert(0, block)
        else:
            part, rest = block.split(available)
            if part is None and first:  # a table row taller than a page: set it anyway
                part, rest = block, None
            if part is not None:
                pages[-1].blocks.append((y + space, part))
                y += space + part.height_in
            if rest is None:
                continue
            queue.insert(0, rest)
        while pages[-1].blocks and pages[-1].blocks[-1][1].keep_with_next:
            queue.insert(0, pages[-1].blocks.pop()[1])  # a heading goes with what follows
        pages.append(Page())
        y = TOP_IN
    return [page for page in pages if page.blocks]


def layout(content: ReportContent) -> list[Page]:
    """The report's pages: where every block sits."""
    return flow(report_blocks(content))


def draw_page(page: Page, footer: str, number: int) -> Figure:
    """One A4 page of the report, with its footer and page number."""
    fig = Figure(figsize=A4_IN)
    for top, block in page.blocks:
        block.draw(fig, top)
    y = A4_IN[1] - BOTTOM_IN + 0.35
    _text(fig, MARGIN_IN, y, footer, 7, color=GREY)
    fig.text(
        _fx(A4_IN[0] - MARGIN_IN),
        _fy(y),
        f"page {number}",
        fontsize=7,
        color=GREY,
        ha="right",
        va="top",
    )
    return fig


def write_pdf(content: ReportContent, path: str | os.PathLike) -> None:
    """Write the report's PDF to `path` atomically."""
    footer = f"Corrugation study {content.study} · {content.generated_utc}"
    with atomic_path(path) as tmp:
        metadata = {"Title": f"Corrugation study {content.study}", "CreationDate": None}
        with PdfPages(tmp, metadata=metadata) as pdf:
            for number, page in enumerate(layout(content), start=1):
                pdf.savefig(draw_page(page, footer, number))
