"""What a study's config says, each read one way: its model parameters, its inputs
(the model's, then the model-parameter factors), and the base point of its designs."""

from __future__ import annotations

from corrugation.names import MODEL_INPUTS
from corrugation.scenario import ModelParameters
from corrugation.study.errors import ConfigError
from corrugation.study.factors import factor_value, is_factor

__all__ = ["design_base", "model_parameters", "named_inputs", "study_inputs"]


def model_parameters(config: dict) -> ModelParameters:
    """The study's `fixed.params` as `ModelParameters`, or `ConfigError`."""
    try:
        return ModelParameters.from_dict(config["fixed"]["params"])
    except ValueError as error:
        raise ConfigError(f"config fixed.{error}") from error


def named_inputs(config: dict) -> dict[str, dict]:
    """Every place of the config that names inputs: {config key: {name: ...}}."""
    named = {"parameters": config["parameters"], "base": config["base"]}
    designs = config["designs"]
    if "oat" in designs:
        named["designs.oat.levels"] = designs["oat"]["levels"]
    if "grid" in designs:
        named["designs.grid.factors"] = designs["grid"]["factors"]
    if "calibration" in config:
        named["calibration.parameters"] = config["calibration"]["parameters"]
    return named


def study_inputs(config: dict) -> tuple[str, ...]:
    """The design's input columns: the model's inputs, then every model-parameter
    factor (`group.field`) in the order the config first names it."""
    factors = [n for names in named_inputs(config).values() for n in names if is_factor(n)]
    return (*MODEL_INPUTS[config["model"]], *dict.fromkeys(factors))


def design_base(config: dict) -> dict:
    """`base`, with each factor it omits at the value of the study's model parameters."""
    params = model_parameters(config)
    base = dict(config["base"])
    for name in study_inputs(config):
        if name not in base:
            base[name] = factor_value(name, params)
    return base
