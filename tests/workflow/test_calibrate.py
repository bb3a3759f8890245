"""Calibration through Snakemake: responses the model gives at a known parameter point
are recovered, the refinement reruns from the cache, and the report gives the verdict."""

from __future__ import annotations

import pytest

from corrugation import ModelParameters, Scenario, simulate
from corrugation.study.io import read_parquet_checked

TRUTH = {
    "supports.stiffness_n_per_m": 1.5e7,
    "supports.damping_n_s_per_m": 3.0e4,
    "contact.linear_stiffness_n_per_m": 1.0e9,
}
# (name, depth mm, wavelength m, speed km/h, output): the smooth rail's deflections fix
# k_s (and, through the wheel, K_H); the P2 resonance (λ 1 m at 160 km/h, 44 Hz) fixes c_s;
# short wavelengths at speed load the contact spring.
TARGETS = [
    ("smooth", 0.0, 0.2, 100.0, "rail_disp_max_mm"),
    ("smooth_wheel", 0.0, 0.2, 100.0, "wheel_disp_max_mm"),
    ("p2_disp", 0.5, 1.0, 160.0, "rail_disp_max_mm"),
    ("p2_force", 0.5, 1.0, 160.0, "contact_force_max_kN"),
    ("short_force", 0.2, 0.2, 200.0, "contact_force_max_kN"),
    ("shorter_force", 0.2, 0.1, 200.0, "contact_force_max_kN"),
]
SETTINGS = {"discretisation": "paper", "contact": "linear"}


def synthetic_config() -> dict:
    """Targets computed by the model at TRUTH; a box a factor ~1.5-2 wide around it."""
    group = {}
    for name, value in TRUTH.items():
        g, field = name.split(".")
        group.setdefault(g, {})[field] = value
    params = ModelParameters.from_dict(group)
    targets = []
    for name, depth, wavelength, speed, output in TARGETS:
        scenario = {"depth_mm": depth, "wavelength_m": wavelength, "axle_load_t": 14.875,
                    "speed_kmh": speed}  # fmt: skip
        metrics = simulate(Scenario(**scenario), params=params, **SETTINGS).metrics
        targets.append({"name": name, **scenario, "output": output, "value": metrics[output]})
    box = {
        "supports.stiffness_n_per_m": {"min": 1.0e7, "max": 2.2e7},
        "supports.damping_n_s_per_m": {"min": 1.5e4, "max": 6.0e4},
        "contact.linear_stiffness_n_per_m": {"min": 6.0e8, "max": 1.6e9},
    }
    for spec in box.values():
        spec["distribution"] = "loguniform"
    return {
        "study": "synthetic",
        "fixed": SETTINGS,
        "base": {"depth_mm": 0.5, "wavelength_m": 0.2, "axle_load_t": 14.875, "speed_kmh": 100.0},
        "outputs": ["rail_disp_max_mm"],
        "calibration": {
            "parameters": box,
            "targets": targets,
            "samples": 16,
            "seed": 1,
            "max_evaluations": 30,
            "plausible": {
                "supports.stiffness_n_per_m": {"min": 6.0e6, "max": 6.0e7, "source": "modulus"}
            },
        },
        "shard_size": 50,
    }


@pytest.mark.slow
def test_synthetic_targets_are_recovered_and_the_refinement_reruns_from_the_cache(workdir):
    workdir.write_config(synthetic_config())
    workdir.run()
    analysis = workdir.results("synthetic") / "analysis"
    params = read_parquet_checked(analysis / "calibration_parameters.parquet",
                                  "calibration_parameters").set_index("parameter")  # fmt: skip
    for name, truth in TRUTH.items():
        assert params.loc[name, "optimum"] == pytest.approx(truth, rel=0.02), name
        assert params.loc[name, "plausible_optimum"] == pytest.approx(truth, rel=0.02), name
    summary = read_parquet_checked(analysis / "calibration_summary.parquet", "calibration_summary")
    assert (summary["misfit"] < 1e-4).all()
    assert (summary["start_misfit"] > 1e-3).all()  # the sample alone was not the answer
    report = (workdir.results("synthetic") / "report" / "report.html").read_text()
    assert "a physically plausible single-layer track reproduces the targets" in report
    assert "calibration_misfit_map" in report

    workdir.run("--forcerun", "calibrate")
    again = read_parquet_checked(analysis / "calibration_summary.parquet", "calibration_summary")
    assert (again["computed"] == 0).all()
    assert (again["reused"] > 0).all()
    assert again["misfit"].tolist() == summary["misfit"].tolist()
