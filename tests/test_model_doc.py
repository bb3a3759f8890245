"""docs/model.md cannot drift from the code: its parameter tables are the code's defaults,
and the numbers it derives from them (static load, contact stiffness, static deflection,
step counts) are recomputed here."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest

from corrugation import ModelParameters, Scenario
from corrugation.model.contact import linearised_stiffness
from corrugation.model.system import build_system
from corrugation.model.vehicle import static_wheel_load_n
from corrugation.simulation import static_rail_deflection_m
from corrugation.solver.discretisation import choose_discretisation

DOC = (Path(__file__).resolve().parents[1] / "docs" / "model.md").read_text()
PARAMS = ModelParameters()
DEFAULTS = {
    f.name: getattr(getattr(PARAMS, group.name), f.name)
    for group in dataclasses.fields(ModelParameters)
    for f in dataclasses.fields(getattr(PARAMS, group.name))
}


# The track options (Timoshenko rail, two-layer support) have a page of their own.
TRACK_DOC = (Path(__file__).resolve().parents[1] / "docs" / "track-models.md").read_text()


def _cells(line: str) -> list[str]:
    return [cell.strip() for cell in line.strip().strip("|").split("|")]


def table_defaults() -> dict[str, str]:
    """`field` -> its default column, from every table row of the two pages naming a
    field: docs/model.md's `| quantity | symbol | field | default |` and
    docs/track-models.md's `| group.field | default | ... |` (a choice: `| values | default |`)."""
    rows = {}
    for line in DOC.splitlines():
        cells = _cells(line)
        if len(cells) == 4 and re.fullmatch(r"`\w+`", cells[2]):
            rows[cells[2].strip("`")] = cells[3]
    for line in TRACK_DOC.splitlines():
        cells = _cells(line)
        if len(cells) == 3 and re.fullmatch(r"`\w+\.\w+`", cells[0]):
            field = cells[0].strip("`").split(".")[1]
            rows[field] = cells[2] if cells[1].startswith("`") else cells[1]
    return rows


def first_number(text: str) -> float:
    match = re.match(r"(\d[\d ]*(?:\.\d+)?(?:e-?\d+)?)", text)
    return float(match.group(1).replace(" ", ""))


def test_every_parameter_table_row_is_the_codes_default():
    rows = table_defaults()
    assert set(rows) == set(DEFAULTS)  # every field documented, nothing else
    for name, text in rows.items():
        if DEFAULTS[name] is None:  # K_H: linearised at the static wheel load
            assert text.startswith("unset"), name
        elif DEFAULTS[name] in ((), ""):  # a table or a file: none by default
            assert text.startswith("none"), name
        elif isinstance(DEFAULTS[name], str):  # a choice: the default named in backticks
            assert text == f"`{DEFAULTS[name]}`", name
        else:
            assert first_number(text) == pytest.approx(DEFAULTS[name], rel=1e-12), name


def test_derived_numbers_quoted_in_the_page():
    params = ModelParameters()
    assert "`P₀ = Q·g/2 = 72.96 kN`" in DOC
    assert static_wheel_load_n(14.875) / 1e3 == pytest.approx(72.96, abs=0.005)
    for axle, quoted in ((14.875, "1.21e9 N/m at 14.875 t"), (10.0, "1.06e9 at 10 t")):
        assert quoted in DOC
        stiffness = linearised_stiffness(params.contact, static_wheel_load_n(axle))
        assert stiffness == pytest.approx(first_number(quoted), rel=0.005 / 1.2)
    assert "1.38e9 at 22 t" in DOC
    stiffness = linearised_stiffness(params.contact, static_wheel_load_n(22.0))
    assert stiffness == pytest.approx(1.38e9, rel=0.005 / 1.38)
    smooth = build_system(params, Scenario(0.0, 0.2, 14.875, 100.0), 1, "linear")
    assert "(1.95 mm, `static_rail_disp_mm` at 14.875 t)" in DOC
    assert "static deflection 1.95 mm" in DOC
    assert static_rail_deflection_m(smooth) * 1e3 == pytest.approx(1.95, abs=0.005)


@pytest.mark.parametrize(
    ("quoted", "name", "depth", "wavelength", "speed"),
    [
        ("195 steps of 4.985 ms", "paper", 0.5, 0.2, 100.0),
        ("5,400 steps of 0.18 ms on 2 elements per bay", "converged", 0.5, 0.2, 100.0),
        ("21,600 steps of 22.5 µs on 4", "converged", 1.0, 0.05, 200.0),
    ],
)
def test_step_counts_quoted_in_the_page(quoted, name, depth, wavelength, speed):
    assert quoted in DOC.replace("\n  ", " ")
    params = ModelParameters()
    scenario = Scenario(depth, wavelength, 14.875, speed)
    choice = choose_discretisation(
        name, scenario.depth_m, scenario.wavelength_m, scenario.speed_m_per_s, params.rail
    )
    system = build_system(params, scenario, choice.elements_per_bay, "linear")
    dt, n_steps = choice.steps(system.duration_s)
    steps, step, unit = re.match(r"([\d,]+) steps of ([\d.]+) (ms|µs)", quoted).groups()
    assert n_steps == int(steps.replace(",", ""))
    scale = 1e3 if unit == "ms" else 1e6
    assert round(dt * scale, len(step.split(".")[1])) == pytest.approx(float(step))
    if " on " in quoted:
        assert choice.elements_per_bay == int(quoted.split(" on ")[1].split()[0])
