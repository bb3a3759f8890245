"""config/roughness.yaml passes the config checks, and its runs carry the ISO 3095
background with the seed and the level as factors."""

from pathlib import Path

import yaml
from snakemake.utils import validate

from corrugation.study.config import check_config
from corrugation.study.design import build_design


def as_spec(config):
    """A test's config dict (or a spec) as the `StudySpec` the library takes."""
    from corrugation.study.spec import StudySpec

    if isinstance(config, StudySpec):
        return config
    import copy

    from corrugation.study.load import load_study

    if config and {"study", "base"} <= set(config):
        return load_study(copy.deepcopy(dict(config)))
    return _partial(config or {})


def _partial(config):
    """A hand-built part of a config (what a report test needs) as a spec-shaped record:
    only the keys it gives, the others empty."""
    from types import SimpleNamespace

    from corrugation.study.spec import Designs, GridDesign, OatDesign, SobolDesign

    designs = config.get("designs", {})
    sobol = designs.get("sobol")
    return SimpleNamespace(
        study=config.get("study", ""),
        model=config.get("model", ""),
        outputs=tuple(config.get("outputs", ())),
        parameters=dict.fromkeys(config.get("parameters", {})),  # names only
        given_base=dict(config.get("base", {})),
        designs=Designs(
            oat=OatDesign(designs["oat"]["levels"]) if "oat" in designs else None,
            grid=GridDesign(designs["grid"]["factors"]) if "grid" in designs else None,
            sobol=SobolDesign(
                sobol["n"], sobol.get("second_order", False), sobol.get("seed"), sobol.get("until")
            )
            if sobol
            else None,  # fmt: skip
        ),
        variants={},
        fixed=SimpleNamespace(overrides={}),
        calibration=None,
        histories=(),
        raw=config,
    )


def _minimal():
    return {"study": "t", "model": "ishigami", "parameters": {"x1": {"min": 0.0, "max": 1.0}},
            "base": {"x1": 0.5, "x2": 0.0, "x3": 0.0}, "outputs": ["y"],
            "designs": {"oat": {"levels": {"x1": [0.0, 1.0]}}}}  # fmt: skip


ROOT = Path(__file__).resolve().parents[2]


def test_the_roughness_study_is_valid_and_varies_seed_and_level():
    config = yaml.safe_load((ROOT / "config" / "roughness.yaml").read_text())
    validate(config, str(ROOT / "workflow" / "schemas" / "config.schema.yaml"))
    check_config(config)
    design = build_design(as_spec(config))
    sobol, pce = config["designs"]["sobol"]["n"], config["designs"]["surrogate"]["n"]
    assert len(design) == sobol * (6 + 2) + pce
    # the two designs share their seed, so their first point (one run) is the same
    assert design.groupby("design")["run_id"].nunique().to_dict() == {
        "sobol": sobol * (6 + 2),
        "surrogate": pce,
    }
    assert design["profile.seed"].between(0, 1000).all()
    assert design["profile.level_offset_db"].between(-10, 10).all()
    assert config["fixed"]["params"]["profile"]["kind"] == "spectrum"
