"""What a study's raw says, each read one way: its model parameters, its inputs
(the model's, then the model-parameter factors), and the base point of its designs."""

from __future__ import annotations

from corrugation.names import MODEL_INPUTS
from corrugation.scenario import ModelParameters
from corrugation.study.errors import ConfigError
from corrugation.study.factors import factor_value, is_factor

__all__ = ["design_base", "model_parameters", "named_inputs", "study_inputs"]


def model_parameters(raw: dict) -> ModelParameters:
    """The study's `fixed.params` as `ModelParameters`, or `ConfigError`."""
    try:
        return ModelParameters.from_dict(raw["fixed"]["params"])
    except ValueError as error:
        raise ConfigError(f"config fixed.{error}") from error


def named_inputs(raw: dict) -> dict[str, dict]:
    """Every place of the raw config that names inputs: {config key: {name: ...}}."""
    named = {"parameters": raw["parameters"], "base": raw["base"]}
    designs = raw["designs"]
    if "oat" in designs:
        named["designs.oat.levels"] = designs["oat"]["levels"]
    if "grid" in designs:
        named["designs.grid.factors"] = designs["grid"]["factors"]
    if "calibration" in raw:
        named["calibration.parameters"] = raw["calibration"]["parameters"]
    return named


def study_inputs(raw: dict) -> tuple[str, ...]:
    """The design's input columns: the model's inputs, then every model-parameter
    factor (`group.field`) in the order the config first names it."""
    factors = [n for names in named_inputs(raw).values() for n in names if is_factor(n)]
    return (*MODEL_INPUTS[raw["model"]], *dict.fromkeys(factors))


def design_base(raw: dict) -> dict:
    """`base`, with each factor it omits at the value of the study's model parameters."""
    params = model_parameters(raw)
    base = dict(raw["base"])
    for name in study_inputs(raw):
        if name not in base:
            base[name] = factor_value(name, params)
    return base
