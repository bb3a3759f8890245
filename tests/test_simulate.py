"""The public API: closed-form and limiting checks of whole runs, and bad input."""

import math

import numpy as np
import pandas as pd
import pytest

import corrugation.simulation as simulate_module
from corrugation import ModelParameters, Scenario, SimulationError, simulate
from corrugation.solver.history import History
from corrugation.solver.metrics import METRIC_NAMES


def test_metrics_have_exactly_the_model_names_and_history_is_a_frame():
    result = simulate(Scenario(0.5, 0.2, 14, 100), history=True)
    assert tuple(result.metrics) == METRIC_NAMES
    assert isinstance(result.history, pd.DataFrame)
    assert {
        "time_s",
        "vehicle_position_m",
        "rail_mid_disp_mm",
        "contact_force_1_kN",
        "rail_disp_wheel_4_mm",
    } <= set(result.history.columns)
    assert len(result.history) == result.metrics["n_steps"] + 1
    assert result.metrics["dynamic_factor"] == pytest.approx(
        result.metrics["contact_force_max_kN"] / (14 * 9.81 / 2)
    )
    assert simulate(Scenario(0.5, 0.2, 14, 100)).history is None


def test_walking_speed_on_smooth_rail_is_quasi_static():
    metrics = simulate(Scenario(0.0, 0.2, 14.875, 5.0)).metrics
    assert metrics["rail_disp_max_mm"] == pytest.approx(metrics["static_rail_disp_mm"], rel=0.01)
    assert metrics["static_rail_disp_mm"] == pytest.approx(1.96, rel=0.02)
    assert metrics["contact_force_max_kN"] == pytest.approx(72.963, rel=0.01)


def test_linear_dynamic_increment_is_proportional_to_depth():
    base = dict(wavelength_m=0.2, axle_load_t=14.875, speed_kmh=100.0)
    smooth = simulate(Scenario(depth_mm=0.0, **base)).metrics["rail_disp_max_mm"]
    half = simulate(Scenario(depth_mm=0.5, **base)).metrics["rail_disp_max_mm"] - smooth
    one = simulate(Scenario(depth_mm=1.0, **base)).metrics["rail_disp_max_mm"] - smooth
    assert one / half == pytest.approx(2.0, rel=0.02)


def test_hertz_agrees_with_linear_for_small_corrugation():
    scenario = Scenario(0.01, 1.0, 14.875, 50.0)
    linear = simulate(scenario, contact="linear").metrics
    hertz = simulate(scenario, contact="hertz").metrics
    for name in (
        "rail_disp_max_mm",
        "rail_disp_mid_max_mm",
        "contact_force_max_kN",
        "contact_force_min_kN",
    ):
        assert hertz[name] == pytest.approx(linear[name], rel=0.01), name
    assert not hertz["contact_loss"]


def test_hertz_loses_contact_and_never_pulls_for_deep_short_corrugation():
    result = simulate(Scenario(1.0, 0.05, 14.875, 200.0), contact="hertz", history=True)
    assert result.metrics["contact_loss"] is True
    assert result.metrics["contact_force_min_kN"] == 0.0
    forces = result.history[[f"contact_force_{i}_kN" for i in range(1, 5)]].to_numpy()
    assert (forces >= 0.0).all()
    linear = simulate(Scenario(1.0, 0.05, 14.875, 200.0), contact="linear").metrics
    assert linear["contact_loss"] is True and linear["contact_force_min_kN"] < 0


def test_paper_discretisation_uses_the_paper_mesh_and_step():
    metrics = simulate(Scenario(0.5, 0.2, 14.875, 100.0), discretisation="paper").metrics
    assert metrics["elements_per_bay"] == 1
    assert metrics["dt_s"] == pytest.approx(0.005, rel=0.01)
    assert metrics["n_steps"] * metrics["dt_s"] == pytest.approx(27.0 / (100 / 3.6))


BAD_SCENARIOS = [
    (dict(depth_mm=-0.1), "depth_mm = -0.1 must be >= 0"),
    (dict(wavelength_m=0.0), "wavelength_m = 0.0 must be > 0"),
    (dict(wavelength_m=-1.0), "wavelength_m = -1.0 must be > 0"),
    (dict(speed_kmh=0.0), "speed_kmh = 0.0 must be in (0, 500]"),
    (dict(speed_kmh=501.0), "speed_kmh = 501.0 must be in (0, 500]"),
    (dict(axle_load_t=2.0), "axle_load_t = 2.0 must exceed 2.5 t"),
    (dict(depth_mm=math.nan), "depth_mm = nan must be finite"),
    (dict(speed_kmh=math.inf), "speed_kmh = inf must be finite"),
    (dict(axle_load_t="heavy"), "axle_load_t = 'heavy' must be a number"),
]


@pytest.mark.parametrize(("change", "message"), BAD_SCENARIOS)
def test_bad_scenarios_are_refused_before_any_work(change, message, monkeypatch):
    def no_work(*args, **kwargs):
        raise AssertionError("work started")

    monkeypatch.setattr(simulate_module, "build_system", no_work)
    fields = dict(depth_mm=0.5, wavelength_m=0.2, axle_load_t=14.0, speed_kmh=100.0) | change
    with pytest.raises(ValueError) as error:
        simulate(Scenario(**fields))
    assert message in str(error.value)


@pytest.mark.parametrize(
    ("option", "message"),
    [
        (
            dict(discretisation="fine"),
            "discretisation = 'fine' is unknown; allowed: converged, paper",
        ),
        (dict(contact="elastic"), "contact = 'elastic' is unknown; allowed: linear, hertz"),
    ],
)
def test_unknown_option_names_are_refused(option, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(")):
        simulate(Scenario(0.5, 0.2, 14, 100), **option)


def test_unknown_model_override_is_refused():
    with pytest.raises(ValueError, match="params.supports.stifness_n_per_m is unknown"):
        ModelParameters.from_dict({"supports": {"stifness_n_per_m": 1e7}})
    with pytest.raises(ValueError, match="params.rail.length_m = -48 must be a number > 0"):
        ModelParameters.from_dict({"rail": {"length_m": -48}})


def test_a_diverging_run_raises_naming_the_scenario(monkeypatch):
    def nan_solver(system, dt, n_steps):
        nan = np.full(n_steps + 1, np.nan)
        return History(
            nan,
            nan,
            nan,
            np.full((n_steps + 1, 4), np.nan),
            np.full((n_steps + 1, 4), np.nan),
            np.full((n_steps + 1, 4), np.nan),
            nan,
        )

    monkeypatch.setitem(simulate_module.SOLVERS, "fast", nan_solver)
    with pytest.raises(SimulationError, match=r"Scenario\(depth_mm=0.5.*non-finite"):
        simulate(Scenario(0.5, 0.2, 14, 100))


def test_newton_failure_in_the_time_loop_raises_simulation_error(monkeypatch):
    import corrugation.solver.newmark as newmark

    # One Newton iteration cannot reach 1e-16 m once the wheels start to bounce.
    monkeypatch.setattr(newmark, "NEWTON_MAX_ITERATIONS", 1)
    with pytest.raises(SimulationError, match="Newton failed"):
        simulate(Scenario(1.0, 0.05, 14.875, 200.0), contact="hertz")
