"""The README's quick start is run as written, and the numbers it quotes are checked.

The Python block is taken from README.md itself (not copied here), executed, and every
line of it that ends in a quoted number (`expr   # 2.10`) is evaluated and compared at the
precision quoted. The first command-line example's printed table is compared the same
way, line by line (all but `wall_s`, which is a timing).
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import matplotlib
import pytest

from corrugation import cli

README = Path(__file__).resolve().parents[1] / "README.md"
NUMBER = r"-?\d+(?:\.\d+)?(?:e-?\d+)?"


def quick_start_blocks(fence: str) -> list[str]:
    """The fenced `fence` blocks of the README's "Quick start" section."""
    text = README.read_text()
    section = text.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    return re.findall(rf"```{fence}\n(.*?)```", section, flags=re.DOTALL)


def decimals(quoted: str) -> int:
    return len(quoted.split(".")[1]) if "." in quoted else 0


def assert_quoted(value: float, quoted: str, what: str) -> None:
    """`value` rounds to `quoted` at the number of decimals (or digits) quoted."""
    if "e" in quoted.lower():
        mantissa = quoted.lower().split("e")[0]
        digits = len(mantissa.replace("-", "").replace(".", "").lstrip("0"))
        assert float(f"{value:.{digits - 1}e}") == pytest.approx(float(quoted), rel=1e-12), what
        return
    assert round(value, decimals(quoted)) == pytest.approx(float(quoted), abs=1e-12), what


def test_readme_python_quick_start_runs_and_prints_what_it_quotes():
    (block,) = quick_start_blocks("python")
    matplotlib.use("Agg")  # the block plots a history
    namespace: dict = {}
    exec(compile(block, "README.md quick start", "exec"), namespace)
    checked = 0
    for line in block.splitlines():
        match = re.fullmatch(rf"(\S.*?)\s+#\s*({NUMBER})\s*", line)
        if match:
            expression, quoted = match.groups()
            assert_quoted(float(eval(expression, namespace)), quoted, line)
            checked += 1
    assert checked >= 1  # the README quotes the headline number (2.10)
    matplotlib.pyplot.close("all")


def test_readme_command_line_example_prints_what_it_quotes(capsys):
    (console,) = quick_start_blocks("console")
    first_command, *lines = console.split("$ ")[1].splitlines()
    argv = shlex.split(first_command)
    assert argv[0] == "corrugation"
    assert cli.main(argv[1:]) == 0
    printed = dict(line.split()[:2] for line in capsys.readouterr().out.splitlines())
    quoted = dict(line.split()[:2] for line in lines if line.strip())
    assert set(quoted) == set(printed)
    for name, text in quoted.items():
        if name == "wall_s":
            continue
        if text in ("True", "False"):
            assert printed[name] == text, name
        else:
            assert_quoted(float(printed[name]), text, name)
