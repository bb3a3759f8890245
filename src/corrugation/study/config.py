"""The checks a study's config must pass before any job runs.

The schema (`workflow/schemas/config.schema.yaml`) catches typos, missing keys and
wrong types; `check_config` then checks what a schema cannot say: names that exist for
the chosen model, ranges that are not empty or reversed, values inside the simulator's
limits, powers of two, and runs that fit the per-run `budget`. Every error is one line
naming the key, its value and what is allowed.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import re

from corrugation.model.profile import shortest_wavelength_m
from corrugation.model.system import run_path_m
from corrugation.model.vehicle import car_body_mass_kg
from corrugation.names import KMH_PER_MS, MODEL_INPUTS
from corrugation.scenario import MAX_SPEED_KMH, ModelParameters, Scenario
from corrugation.simulation import history_memory_bytes
from corrugation.solver.discretisation import (
    F_SYSTEM_HZ,
    bending_wavelength_m,
    run_size,
    sleeper_frequency_hz,
)
from corrugation.solver.metrics import METRIC_NAMES
from corrugation.study.factors import (
    STRING,
    check_factor_name,
    check_factor_value,
    factor_kind,
    factor_value,
    is_factor,
    row_parameters,
    split_row,
)
from corrugation.study.space import DISTRIBUTIONS
from corrugation.study.variants import SINGLE_SETTING_DESIGNS, as_discretisation, variant_configs

__all__ = [
    "MODEL_INPUTS",
    "MODEL_METRICS",
    "ConfigError",
    "check_config",
    "check_yaml_file",
    "corner_travel_m",
    "design_base",
    "design_row_count",
    "design_settings",
    "format_schema_error",
    "history_memory_mb",
    "made_from",
    "model_parameters",
    "over_budget",
    "refinement_run_count",
    "run_cost",
    "study_inputs",
    "with_yaml12_numbers",
]

# What one run returns: every metric of the simulator, or the Ishigami function's `y`.
MODEL_METRICS = {"vehicle_track": METRIC_NAMES, "ishigami": ("y", "wall_s")}
# Timing is not a result: it changes from run to run.
NOT_OUTPUTS = ("wall_s",)
DESIGN_KEYS = ("model", "fixed", "parameters", "base", "designs", "shard_size", "variants")
# A study's or a history's name: a file name under results/ (the whole string matches).
NAME_PATTERN = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]*")
# Longest name: it becomes `.<name>.parquet.<8 random>.tmp` (under 255 bytes) and a path.
MAX_NAME_CHARS = 200
# What the pipeline writes directly under results/ besides the studies.
RESERVED_STUDY_NAMES = ("cache",)
# An int beyond this is no setting of a study (and may not fit a float or an int64).
MAX_CONFIG_INT = 2**53
# Values a config may hold once YAML's aliases (*name) are expanded: far above any real
# study (5,000 variants are some 10^5), far below a "billion laughs" alias bomb.
MAX_CONFIG_NODES = 1_000_000
# The YAML 1.2 core schema's float (and int, which it tries first): 5.0e6, 1e-3, .5, .inf.
# YAML 1.1 (PyYAML, Snakemake) reads a float without a dot or a signed exponent as a string.
YAML12_FLOAT = re.compile(
    r"[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
    r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN)"
)
YAML12_INT = re.compile(r"[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+")


class ConfigError(ValueError):
    """A config that the pipeline refuses; the message names the key, value and allowed."""


def design_settings(config: dict) -> dict:
    """The part of the config that decides the design table (and so every shard)."""
    settings = {key: config[key] for key in DESIGN_KEYS if key in config}
    if "calibration" in config:
        from corrugation.study.calibration import design_part  # it builds on this module

        settings["calibration"] = design_part(config["calibration"])
    return settings


# Which config parts decide each kind of table (besides the model and schema versions).
ANALYSIS_KINDS = ("sobol", "sobol_convergence", "morris", "critical_speed", "critical_speed_fit")


def _canonical_json(value) -> str:
    def canon(x):
        if isinstance(x, bool) or x is None or isinstance(x, str):
            return x
        if isinstance(x, int | float):
            return repr(float(x) + 0.0)
        if isinstance(x, dict):
            return {str(k): canon(v) for k, v in x.items()}
        if isinstance(x, list | tuple):
            return [canon(v) for v in x]
        return repr(x)

    return json.dumps(canon(value), sort_keys=True)


def made_from(config: dict, kind: str, name: str | None = None) -> str:
    """A hash (16 hex) of what decides a table of `kind`: the design settings for the
    design, shards and results (`name` unused); the model, fixed settings and the entry
    `name` for a history; the design settings, outputs and `allow_incomplete_sobol` for
    the analysis tables; the whole config for the figures and the report. Every table
    carries it (`io.write_parquet_atomic`), and a table whose hash is not the current
    config's is rebuilt (`results_dir.check_results_dir`)."""
    from corrugation.simulation import MODEL_VERSION
    from corrugation.study.io import SCHEMA_VERSION

    if kind in ("design", "shard", "results"):
        parts = {"design": design_settings(config)}
    elif kind == "history":
        entry = next(e for e in config["histories"] if e["name"] == name)
        parts = {"model": config["model"], "fixed": config["fixed"], "entry": entry}
    elif kind in ANALYSIS_KINDS:
        parts = {
            "design": design_settings(config),
            "outputs": config["outputs"],
            "allow_incomplete_sobol": config.get("allow_incomplete_sobol", False),
        }
    elif kind == "report":
        # figures and report: they draw and print from the whole config (its
        # Configuration section, paper_check, the histories' names), so any change
        # remakes them (Snakemake's params trigger, workflow/rules/report.smk)
        parts = {"config": config}
    elif kind.startswith("calibration_"):
        # rule calibrate: the sample runs, and every setting of the refinement
        parts = {"design": design_settings(config), "calibration": config.get("calibration"),
                 "fixed": config["fixed"]}  # fmt: skip
    else:
        raise ValueError(f"no table kind {kind!r}")
    parts |= {"kind": "history" if kind == "history" else "study", "model_version":
              MODEL_VERSION, "schema_version": SCHEMA_VERSION}  # fmt: skip
    return hashlib.sha256(_canonical_json(parts).encode()).hexdigest()[:16]


def model_parameters(config: dict) -> ModelParameters:
    """The study's `fixed.params` as `ModelParameters`, or `ConfigError`."""
    try:
        return ModelParameters.from_dict(config["fixed"]["params"])
    except ValueError as error:
        raise ConfigError(f"config fixed.{error}") from error


def _named_inputs(config: dict) -> dict[str, dict]:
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
    factors = [n for names in _named_inputs(config).values() for n in names if is_factor(n)]
    return (*MODEL_INPUTS[config["model"]], *dict.fromkeys(factors))


def design_base(config: dict) -> dict:
    """`base`, with each factor it omits at the value of the study's model parameters."""
    params = model_parameters(config)
    base = dict(config["base"])
    for name in study_inputs(config):
        if name not in base:
            base[name] = factor_value(name, params)
    return base


def check_config_size(config) -> None:
    """Refuse a config whose YAML aliases expand beyond `MAX_CONFIG_NODES` values (or
    into themselves), before anything walks it: an alias is one shared object, and every
    walk over the config would visit it once per use. Counts each shared object once."""
    sizes: dict[int, int] = {}
    open_ids: set[int] = set()

    def size(node) -> int:
        if not isinstance(node, dict | list):
            return 1
        key = id(node)
        if key in sizes:
            return sizes[key]
        if key in open_ids:
            raise ValueError("a YAML alias (*name) inside the value it names")
        open_ids.add(key)
        total = 1 + sum(size(item) for item in (node.values() if isinstance(node, dict) else node))
        open_ids.discard(key)
        sizes[key] = total
        return total

    items = config.items() if isinstance(config, dict) else [("", config)]
    for name, value in items:
        try:
            expanded = size(value)
        except RecursionError:
            raise ConfigError(f"config {name}: nested too deeply") from None
        except ValueError as error:
            raise ConfigError(
                f"config {name}: {error} would repeat it without end; a config must not "
                "contain itself"
            ) from None
        if expanded > MAX_CONFIG_NODES:
            raise ConfigError(
                f"config {name}: expands to {expanded:.3g} values once its YAML aliases "
                f"(*name) are repeated; at most {MAX_CONFIG_NODES:g} (an alias bomb?)"
            )


def yaml12_float(text: str) -> float | None:
    """`text` as a float if YAML 1.2's core schema reads it as one, else None."""
    if YAML12_INT.fullmatch(text) or not YAML12_FLOAT.fullmatch(text):
        return None
    return float(text.replace(".", "") if text.lower().lstrip("+-") in (".inf", ".nan") else text)


def with_yaml12_numbers(config: dict, schema) -> dict:
    """`config` (changed in place) with every string where `schema` (a dict, or the path
    of workflow/schemas/config.schema.yaml) wants a number and
    YAML 1.2 reads a float (`5.0e6`, `1e-3`) made that float, as YAML 1.2 would have
    read it; anything else is left for the schema to refuse. Inside the free-form
    `fixed.params` groups every such string is converted (their string fields hold
    names). Refuses an alias bomb first (`check_config_size`)."""
    check_config_size(config)
    if not isinstance(schema, dict):
        import yaml

        with open(schema) as handle:
            schema = yaml.safe_load(handle)
    return _numbers(config, schema, schema)


def _resolved(schema: dict, root: dict) -> list[dict]:
    """`schema` and its `anyOf`/`oneOf` alternatives, `$ref`s followed."""
    if "$ref" in schema:
        node = root
        for part in schema["$ref"].removeprefix("#/").split("/"):
            node = node[part]
        schema = {**node, **{k: v for k, v in schema.items() if k != "$ref"}}
    found = [schema]
    for key in ("anyOf", "oneOf"):
        for alternative in schema.get(key, []):
            found += _resolved(alternative, root)
    return found


def _types(schema: dict) -> list:
    kind = schema.get("type", [])
    return kind if isinstance(kind, list) else [kind]


def _numbers(value, schema: dict, root: dict):
    schemas = _resolved(schema, root)
    if isinstance(value, str):
        if any("number" in _types(s) for s in schemas):
            number = yaml12_float(value)
            return value if number is None else number
        return value
    if isinstance(value, dict):
        for key, item in value.items():
            for s in schemas:
                sub = _property_schema(s, key)
                if sub is not None:
                    value[key] = _numbers(item, sub, root)
                    break
    elif isinstance(value, list):
        for s in schemas:
            if isinstance(s.get("items"), dict):
                value[:] = [_numbers(item, s["items"], root) for item in value]
                break
    return value


# A mapping the schema leaves open (a `fixed.params` group): any YAML 1.2 float converts.
_FREE_NUMBER = {"type": ["number", "string"]}


def _property_schema(schema: dict, key) -> dict | None:
    if "object" not in _types(schema) and "properties" not in schema:
        return None
    if key in schema.get("properties", {}):
        return schema["properties"][key]
    extra = schema.get("additionalProperties")
    if isinstance(extra, dict):
        return extra
    if extra is None and not schema.get("properties"):
        return _FREE_NUMBER
    return None


def format_schema_error(error) -> str:
    """One line for a `jsonschema.ValidationError`: the key, its value, what is allowed."""
    path = ".".join(str(p) for p in error.absolute_path)
    where = f" {path}" if path else ""
    value = error.instance
    if error.validator == "additionalProperties":
        allowed = ", ".join(error.schema.get("properties", {})) or "none"
        known = set(error.schema.get("properties", {}))
        extra = ", ".join(repr(k) for k in value if k not in known)
        return f"config{where}: unknown key {extra}; allowed keys: {allowed}"
    if error.validator == "required":
        return f"config{where}: {error.message}"
    if error.validator in ("maxProperties", "maxItems"):
        limit = error.validator_value
        return f"config{where}: {len(value)} entries; at most {limit} allowed (the schema)"
    if error.validator == "type" and isinstance(value, str) and _looks_numeric(value):
        if "integer" in error.validator_value:
            return (
                f"config{where} = {value!r} was read as a string, not a number: an integer "
                "is wanted here; write its digits (e.g. 1000000000 for 1e9), unquoted"
            )
        return f"config{where} = {value!r} was read as a string, not a number; unquote it"
    if error.validator == "enum":
        allowed = ", ".join(map(str, error.schema["enum"]))
        if "propertyNames" in error.schema_path:
            return f"config{where}: unknown name {value!r}; allowed: {allowed}"
        return f"config{where} = {value!r} is not allowed; allowed: {allowed}"
    if error.validator == "anyOf" and path.endswith("discretisation"):
        return (
            f"config{where} = {_short(value)} is not allowed; allowed: converged, paper, or "
            "an explicit step {dt_s: seconds > 0 and <= 0.05, elements_per_bay: 1 to 64}"
        )
    if error.validator == "anyOf" and "propertyNames" in error.schema_path:
        names = dict.fromkeys(n for inputs in MODEL_INPUTS.values() for n in inputs)
        return (
            f"config{where}: unknown name {value!r}; allowed: {', '.join(names)}, "
            "or a model parameter written group.field (e.g. supports.stiffness_n_per_m)"
        )
    message = error.message if len(error.message) <= 160 else error.message[:157] + "..."
    return f"config{where} = {_short(value)}: {message}"


def _looks_numeric(text: str) -> bool:
    return yaml12_float(text) is not None or YAML12_INT.fullmatch(text) is not None


def _short(value, limit: int = 80) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def check_config(config: dict) -> None:
    """Raise `ConfigError` for the first problem a schema cannot catch.

    `config` must already have passed the schema (with its defaults filled). A study
    with `variants` is checked as each of its variants.
    """
    check_config_size(config)
    _check_finite_numbers(config, "config")
    _check_file_names(config)
    _check_run_count(config)
    if config.get("paper_check"):
        _check_paper(config)
    if config.get("variants"):
        _check_variants(config)
        return
    params = model_parameters(config)
    _check_names(config)
    _check_ranges(config)
    _check_designs(config)
    _check_histories(config)
    if "calibration" in config:
        from corrugation.study.calibration import check_calibration  # it builds on this module

        check_calibration(config)
    if config["model"] == "vehicle_track":
        points = _box_points(config)
        _check_limits(config, points)
        _check_budget(config, params, points)


def _check_variants(config: dict) -> None:
    """Each variant is a study of its own; prefix its messages with its name."""
    if "calibration" in config:
        # one sample's target runs would come from every variant, and its misfit mix them
        raise ConfigError(
            f"config calibration: not offered in a study with variants "
            f"({', '.join(config['variants'])}): the samples would mix the variants' runs; "
            "calibrate each setting in a study of its own (its fixed settings, no variants)"
        )
    for name, one in variant_configs(config).items():
        single = [d for d in SINGLE_SETTING_DESIGNS if d in one["designs"]]
        if single:
            raise ConfigError(
                f"config variants.{name}: designs.{single[0]} is not offered inside a study "
                "with variants (its indices assume one setting); run it as its own study"
            )
        try:
            check_config({k: v for k, v in one.items() if k != "paper_check"})  # the study's
        except ConfigError as error:
            raise ConfigError(f"{error} (in variants.{name})") from None


def _check_paper(config: dict) -> None:
    """What the paper's tables and figures read (`study.paper`): the three settings as
    variants, each with a grid through Fig. 5's scenarios."""
    from corrugation.study.paper import GRID_NEEDS, SETTINGS  # only a paper check needs it

    if config["model"] != "vehicle_track":
        raise ConfigError(
            f"config paper_check = true: model {config['model']} is not the paper's; "
            "use model vehicle_track (see config/paper.yaml)"
        )
    variants = config.get("variants") or {}
    missing = [name for name in SETTINGS if name not in variants]
    if missing:
        raise ConfigError(
            f"config paper_check = true needs the variants {', '.join(SETTINGS)}; missing: "
            f"{', '.join(missing)} (see config/paper.yaml)"
        )
    configs = variant_configs(config)
    for name in SETTINGS:
        one = configs[name]
        where = f"config variants.{name}"
        factors = one["designs"].get("grid", {}).get("factors")
        if factors is None:
            raise ConfigError(
                f"{where}: paper_check = true needs a grid design in this variant (Figs. 5 "
                "and 6); give designs.grid as in config/paper.yaml"
            )
        for input_name, needed in GRID_NEEDS.items():
            values = factors.get(input_name, [one["base"].get(input_name)])
            lacking = [v for v in needed if not any(_same(v, x) for x in values)]
            if lacking:
                source = "designs.grid.factors" if input_name in factors else "base"
                raise ConfigError(
                    f"{where}: {source}.{input_name} = {values} lacks "
                    f"{', '.join(f'{v:g}' for v in lacking)}, which paper_check = true needs "
                    f"(Fig. 5: {', '.join(f'{k} {_needs(v)}' for k, v in GRID_NEEDS.items())})"
                )


def _same(a: float, b) -> bool:
    """`b` is the number `a` (as `study.paper` matches a run's scenario)."""
    number = isinstance(b, int | float) and not isinstance(b, bool)
    return number and math.isclose(a, b, rel_tol=1e-12)


def _needs(values: tuple) -> str:
    return "/".join(f"{v:g}" for v in values)


def _check_finite_numbers(value, where: str) -> None:
    """Every number in the config finite and of a sane size: one line naming the key,
    not an OverflowError from deep inside a check."""
    if isinstance(value, dict):
        for key, item in value.items():
            _check_finite_numbers(item, f"{where}.{key}" if where != "config" else f"config {key}")
    elif isinstance(value, list):
        for i, item in enumerate(value):
            _check_finite_numbers(item, f"{where}[{i}]")
    elif isinstance(value, bool):
        return
    elif isinstance(value, int) and abs(value) > MAX_CONFIG_INT:
        digits = len(str(abs(value)))
        raise ConfigError(
            f"{where} = an integer of {digits} digits is too large (at most {MAX_CONFIG_INT:g})"
        )
    elif isinstance(value, float) and not math.isfinite(value):
        raise ConfigError(f"{where} = {value} must be a finite number")


def _check_file_names(config: dict) -> None:
    named = [("study", config["study"])]
    named += [(f"histories[{i}].name", e["name"]) for i, e in enumerate(config["histories"])]
    for where, name in named:
        if len(name) > MAX_NAME_CHARS:
            raise ConfigError(
                f"config {where} = {_short(name, 40)} has {len(name)} characters; at most "
                f"{MAX_NAME_CHARS} (it is a file name)"
            )
        if NAME_PATTERN.fullmatch(name) is None:
            raise ConfigError(
                f"config {where} = {name!r} must be letters, digits, '_', '.', '-' only, "
                "starting with a letter or digit (no spaces, no trailing newline)"
            )
    if config["study"].lower() in RESERVED_STUDY_NAMES:
        raise ConfigError(
            f"config study = {config['study']!r} is reserved (results/{config['study']}/ is "
            f"the pipeline's own: {', '.join(RESERVED_STUDY_NAMES)}); choose another name"
        )


def design_row_count(config: dict) -> int:
    """Rows of the design, from the config alone (no sampling): an upper bound on its
    distinct runs."""
    if config.get("variants"):
        return sum(design_row_count(one) for one in variant_configs(config).values())
    designs = config["designs"]
    d = len(config["parameters"])
    rows = 0
    if "oat" in designs:
        rows += sum(len(values) for values in designs["oat"]["levels"].values())
    if "grid" in designs:
        rows += math.prod(len(values) for values in designs["grid"]["factors"].values())
    if "sobol" in designs:
        sobol = designs["sobol"]
        rows += sobol["n"] * ((2 * d + 2) if sobol.get("second_order") else (d + 2))
    if "morris" in designs:
        rows += designs["morris"]["trajectories"] * (d + 1)
    if "calibration" in config:
        section = config["calibration"]
        rows += section["samples"] * len(section["targets"])
    return rows


def refinement_run_count(config: dict) -> int:
    """The most runs the calibration's refinement adds to its sample runs: each search
    (the box, and the plausible ranges if given) evaluates every target up to
    `max_evaluations` times, each with a Jacobian of one step per parameter, and the
    tables evaluate the best sample and each optimum once more."""
    section = config.get("calibration")
    if not section:
        return 0
    searches = 2 if section.get("plausible") else 1
    evaluations = section.get("max_evaluations", 50) * (len(section["parameters"]) + 1) + 1
    return (searches * evaluations + 1 + searches) * len(section["targets"])


def _check_run_count(config: dict) -> None:
    rows = design_row_count(config)
    limit = config["budget"]["max_runs"]
    refinement = 0 if config.get("variants") else refinement_run_count(config)
    if rows + refinement > limit:
        if "calibration" in config and not config.get("variants"):
            section = config["calibration"]
            raise ConfigError(
                f"config calibration: the design has {rows} rows (calibration.samples = "
                f"{section['samples']} x {len(section['targets'])} targets among them) and "
                f"the refinement up to {refinement} runs, over budget.max_runs = {limit} "
                "(fewer calibration.samples, targets or max_evaluations, a smaller design; "
                "or raise the budget)"
            )
        raise ConfigError(
            f"config designs: the design has {rows} rows, over budget.max_runs = {limit} "
            "(a smaller sobol.n, fewer grid values or trajectories; or raise the budget)"
        )


def check_yaml_file(path) -> None:
    """Refuse a YAML config file that repeats a key in one mapping (YAML keeps the last
    silently) or opts into YTE templating (`__use_yte__`: code that runs as the config
    loads); one line naming the file, the key and line. Only safe YAML is constructed."""
    import yaml

    class _Strict(yaml.SafeLoader):
        pass

    def mapping(loader, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            key = loader.construct_object(key_node, deep=deep)
            if key in seen:
                raise ConfigError(
                    f"config file {path}: key {key!r} is given twice (lines "
                    f"{seen[key] + 1} and {key_node.start_mark.line + 1}); YAML would keep "
                    "the last silently"
                )
            seen[key] = key_node.start_mark.line
        return loader.construct_mapping(node, deep=deep)

    _Strict.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, mapping)
    try:
        with open(path) as handle:
            loaded = yaml.load(handle, Loader=_Strict)  # noqa: S506 (a SafeLoader subclass)
    except yaml.YAMLError as error:
        reason = " ".join(str(error).split())
        raise ConfigError(f"config file {path}: not valid YAML ({reason})") from None
    check_config_size(loaded)  # before Snakemake's merge walks it
    if isinstance(loaded, dict) and loaded.get("__use_yte__"):
        raise ConfigError(
            f"config file {path}: __use_yte__ turns on YTE templating, which runs Python "
            "while the config loads; this workflow refuses templated configs (write plain "
            "YAML)"
        )


def _check_names(config: dict) -> None:
    model = config["model"]
    inputs = MODEL_INPUTS[model]
    allowed = ", ".join(inputs)
    fixed_params = config["fixed"]["params"]
    for where, names in _named_inputs(config).items():
        for name in names:
            if is_factor(name) and model == "vehicle_track":
                _check_factor(config, where, name, fixed_params)
            elif name not in inputs:
                raise ConfigError(
                    f"config {where}.{name}: no such parameter for model {model}; "
                    f"allowed: {allowed}"
                )
            elif where != "parameters":
                _check_numbers(f"{where}.{name}", names[name])
    missing = [name for name in inputs if name not in config["base"]]
    if missing:
        raise ConfigError(
            f"config base: missing {', '.join(missing)}; base must give every input of "
            f"model {model} ({allowed})"
        )
    metrics = [m for m in MODEL_METRICS[model] if m not in NOT_OUTPUTS]
    for output in config["outputs"]:
        if output not in metrics:
            shown = ", ".join(metrics[:10]) + (
                f", and {len(metrics) - 10} more (docs/model.md, Outputs of one run)"
                if len(metrics) > 10
                else ""
            )
            raise ConfigError(
                f"config outputs: {output!r} is not a metric of model {model}; allowed: {shown}"
            )


def _check_numbers(where: str, values) -> None:
    """A scenario input's values are numbers (the schema also lets factors' strings in)."""
    for value in values if isinstance(values, list) else [values]:
        if isinstance(value, str):
            raise ConfigError(f"config {where} = {value!r} must be a number (e.g. 5.0e6)")


def _check_factor(config: dict, where: str, name: str, fixed_params: dict) -> None:
    """A model-parameter factor: a real field, set in one place, with sensible values."""
    try:
        group, field = check_factor_name(name)
        kind = factor_kind(name)
    except ValueError as error:
        raise ConfigError(f"config {where}.{name}: {error}") from None
    if field in (fixed_params.get(group) or {}):
        raise ConfigError(
            f"config {where}.{name}: also set in fixed.params.{group}.{field}; a value is "
            "set in one place: remove one of them"
        )
    spec = _named_inputs(config)[where][name]
    if where.endswith("parameters"):
        if kind == STRING:
            raise ConfigError(
                f"config parameters.{name}: a {kind} field has no range to sample; vary it "
                "in designs.oat.levels or designs.grid.factors"
            )
        values = {"min": spec["min"], "max": spec["max"]}
    elif where == "base":
        values = {"": spec}
    else:
        values = {f"[{i}]": value for i, value in enumerate(spec)}
    for key, value in values.items():
        label = f".{key}" if key and not key.startswith("[") else key
        try:
            check_factor_value(name, value)
        except ValueError as error:
            raise ConfigError(f"config {where}.{name}{label} {error}") from None
    if (
        where != "base"
        and (where != "calibration.parameters" or config["designs"])
        and name not in config["base"]
        and factor_value(name, model_parameters(config)) is None
    ):
        raise ConfigError(
            f"config base.{name}: missing; this parameter has no fixed default "
            "(it is computed per run), so a study that varies it must give its base"
        )


def _check_ranges(config: dict) -> None:
    for name, spec in config["parameters"].items():
        lo, hi = spec["min"], spec["max"]
        where = f"config parameters.{name}"
        if not (math.isfinite(lo) and math.isfinite(hi)):
            raise ConfigError(f"{where} = [{lo}, {hi}] must be finite")
        if lo >= hi:
            raise ConfigError(f"{where} = [{lo}, {hi}] is empty or reversed; min must be < max")
        dist = spec.get("distribution", "uniform")
        if dist not in DISTRIBUTIONS:
            raise ConfigError(
                f"{where}.distribution = {dist!r}; allowed: {', '.join(DISTRIBUTIONS)}"
            )
        if dist == "loguniform" and lo <= 0:
            raise ConfigError(f"{where}.min = {lo} must be > 0 for a loguniform distribution")


def _check_designs(config: dict) -> None:
    designs = config["designs"]
    if not designs and "calibration" not in config:
        raise ConfigError(
            "config designs: none given; give at least one of oat, grid, sobol, morris, "
            "or a calibration section"
        )
    for name in ("sobol", "morris"):
        if name in designs and not config["parameters"]:
            raise ConfigError(
                f"config designs.{name} samples the ranges of `parameters`, but none are "
                f"given; add e.g. parameters: {{{MODEL_INPUTS[config['model']][0]}: "
                "{min: ..., max: ...}}"
            )
    if "sobol" in designs:
        n = designs["sobol"]["n"]
        if n < 2 or n & (n - 1):
            lower = 2 ** max(1, int(math.log2(n)))
            raise ConfigError(
                f"config designs.sobol.n = {n} must be a power of two >= 2 "
                f"(Sobol' sequences balance only then); e.g. {lower} or {2 * lower}"
            )
    if "morris" in designs:
        levels = designs["morris"]["levels"]
        if levels < 2 or levels % 2:
            raise ConfigError(
                f"config designs.morris.levels = {levels} must be even and >= 2 "
                "(e.g. 4): odd levels bias the elementary effects"
            )
    if "grid" in designs and config["model"] == "vehicle_track":
        if "speed_kmh" not in designs["grid"]["factors"]:
            raise ConfigError(
                f"config designs.grid.factors = {list(designs['grid']['factors'])} lacks "
                "speed_kmh: the critical-speed stage finds each wavelength's worst speed on "
                "the grid; add e.g. speed_kmh: [50.0, 100.0, 150.0, 200.0]"
            )
    if "grid" in designs:
        for name, values in designs["grid"]["factors"].items():
            if len(set(values)) != len(values):
                raise ConfigError(f"config designs.grid.factors.{name} = {values} repeats a value")


def _check_histories(config: dict) -> None:
    histories = config["histories"]
    if histories and config["model"] != "vehicle_track":
        raise ConfigError(
            f"config histories: model {config['model']} has no time histories; "
            "remove the key or use model vehicle_track"
        )
    names = [entry["name"] for entry in histories]
    for name in names:
        if names.count(name) > 1:
            raise ConfigError(
                f"config histories: name {name!r} is used twice; names must be unique"
            )


def _corner_problem(corner: dict, config: dict) -> tuple[str | None, ModelParameters | None]:
    """(what is wrong with one corner's scenario and parameters, or None; its parameters)."""
    inputs, overrides = split_row(corner)
    try:
        params = row_parameters(config["fixed"]["params"], overrides)
        Scenario(**inputs).validate(params.vehicle)
    except ValueError as error:
        return str(error), None
    return None, params


def _check_limits(config: dict, box_points: list) -> None:
    """Every value a design can produce must be a valid `Scenario` with valid parameters."""
    for where, points in box_points:
        for _, problem, _ in points:
            if problem is not None:
                raise ConfigError(f"config {where}: {problem}")


def _boxes(config: dict) -> list[tuple[str, dict]]:
    """(config key, {input: [values]}) for every set of runs; the extremes of each list
    are the extremes the design can produce (others held at base)."""
    base = {name: [value] for name, value in design_base(config).items()}
    boxes = [("base", base)]
    for name, spec in config["parameters"].items():
        boxes.append((f"parameters.{name}", base | {name: [spec["min"], spec["max"]]}))
    designs = config["designs"]
    for name, values in designs.get("oat", {}).get("levels", {}).items():
        boxes.append((f"designs.oat.levels.{name}", base | {name: values}))
    factors = designs.get("grid", {}).get("factors", {})
    if factors:
        boxes.append(("designs.grid.factors", base | factors))
    if {"sobol", "morris"} & set(designs):
        ranges = {n: [s["min"], s["max"]] for n, s in config["parameters"].items()}
        boxes.append(("parameters", base | ranges))
    for i, entry in enumerate(config["histories"]):
        point = {name: [entry[name]] for name in MODEL_INPUTS[config["model"]]}
        boxes.append((f"histories[{i}] ({entry['name']})", point))
    return boxes


def _box_points(config: dict) -> list[tuple[str, list[tuple]]]:
    """(config key, [(corner, its problem or None, its parameters)]) for every box, the
    corners being those that bound every run of the box; each corner checked once."""
    check = _corner_checker(config)
    return [
        (where, [(point, *check(point)) for point in _bounding_points(box, config, check)])
        for where, box in _boxes(config)
    ]


def bounding_corners(box: dict, config: dict) -> list[dict]:
    """The corners of `box` ({input or factor: [values]}) that bound every run in it for
    the config checks (`_bounding_points`): linear, not exponential, in its numeric
    model parameters."""
    return _bounding_points(box, config, _corner_checker(config))


def _corner_checker(config: dict):
    """`_corner_problem` of a corner, each distinct corner checked once."""
    checked = {}

    def check(point: dict) -> tuple[str | None, ModelParameters | None]:
        key = tuple(point.items())
        if key not in checked:
            checked[key] = _corner_problem(point, config)
        return checked[key]

    return check


def _corners(box: dict) -> list[dict]:
    """The extreme combinations of a box; every value of a string-valued factor."""
    names = list(box)
    extremes = [
        sorted(set(box[n]))
        if any(isinstance(v, str) for v in box[n])
        else sorted({min(box[n]), max(box[n])})
        for n in names
    ]
    return [dict(zip(names, combo, strict=True)) for combo in itertools.product(*extremes)]


def _bounding_points(box: dict, config: dict, check) -> list[dict]:
    """The corners of a box that bound its runs, linear in its numeric model parameters.

    Every corner of the scenario inputs (at most 2^4) and every value of a string-valued
    factor is taken, as before; the numeric model parameters (2^n corners, 2^20 for a
    Morris screening of 20: hours) are not enumerated. What the checks guard is monotone
    in each of them: each field's plausible range (checked value by value), the car body
    mass `4Q - 2m_t - 4m_w` (> 0), the travel `L - margins - 2(l_c + l_t)` (> 0), and the
    steps and memory of the discretisation, which grow with the travel, the highest
    frequency (speed over the sleeper spacing or the wavelength, the sleeper on its pad
    and ballast) and the bending wavenumber. So for each scenario corner we take the box's
    lowest corner, each parameter flipped to its highest end alone (which end is worse
    for each check is read from these), and for each check the corner with every
    parameter at its worse end: 1 + n + 4 corners instead of 2^n. `check(corner)` is
    `_corner_problem` of the corner.
    """
    numeric = [n for n in box if is_factor(n) and len(set(box[n])) > 1
               and not any(isinstance(v, str) for v in box[n])]  # fmt: skip
    ends = {n: (min(box[n]), max(box[n])) for n in numeric}
    rest = {n: values for n, values in box.items() if n not in ends}
    points = []
    for corner in _corners(rest):
        low = corner | {n: lo for n, (lo, _) in ends.items()}
        flipped = {n: low | {n: hi} for n, (_, hi) in ends.items()}
        points.append(low)
        points.extend(flipped.values())
        low_measures = _measures(low, config, check)
        worse = {n: [_is_worse(_measures(p, config, check), low_measures, k)
                     for k in range(len(_CHECK_KEYS))]
                 for n, p in flipped.items()}  # fmt: skip
        for k in range(len(_CHECK_KEYS)):
            joint = low | {n: ends[n][int(worse[n][k])] for n in numeric}
            if joint not in points:
                points.append(joint)
    return points


# Per check, the measures that order two corners (bigger is worse), the check's own first
# and then the smooth quantities behind it, so that a parameter whose effect is hidden by a
# max() or a ceil() at the lowest corner (a sleeper frequency below the wheel's) still
# gets its worse end: car body mass, travel, steps, memory.
_CHECK_KEYS = (
    ("light_body_kg",),
    ("short_travel_m",),
    ("n_steps", "travel_m", "frequency_hz"),
    ("memory_mb", "elements", "n_steps", "travel_m", "frequency_hz"),
)


def _is_worse(measures: dict | None, reference: dict | None, check: int) -> bool:
    """Whether a corner is worse than the reference for one check (invalid is worst)."""
    if measures is None or reference is None:
        return measures is None
    key = _CHECK_KEYS[check]
    return tuple(measures[k] for k in key) > tuple(reference[k] for k in key)


def _measures(point: dict, config: dict, check) -> dict | None:
    """What the checks of one corner measure, or None if the corner is refused."""
    problem, params = check(point)
    if problem is not None:
        return None
    inputs, _ = split_row(point)
    scenario = Scenario(**inputs).as_floats()
    try:
        travel = run_path_m(params)[1]
    except ValueError:
        return None
    cost = run_cost(inputs, as_discretisation(config["fixed"]["discretisation"]), params, travel)
    rail, speed = params.rail, scenario.speed_m_per_s
    excitation = speed / scenario.wavelength_m if scenario.depth_m > 0 else 0.0
    shortest = shortest_wavelength_m(params.profile)
    excitation = max(excitation, speed / shortest if shortest else 0.0)
    frequency = excitation + speed / rail.sleeper_spacing_m + sleeper_frequency_hz(params.supports)
    bays = rail.length_m / rail.sleeper_spacing_m
    return {
        "light_body_kg": -car_body_mass_kg(params.vehicle, scenario.axle_load_t),
        "short_travel_m": -travel,
        "travel_m": travel,
        "n_steps": cost["n_steps"],
        "memory_mb": cost["memory_mb"],
        "frequency_hz": frequency,
        "elements": bays + rail.length_m / bending_wavelength_m(frequency + F_SYSTEM_HZ, rail),
    }


def _check_budget(config: dict, params: ModelParameters, box_points: list) -> None:
    """The converged discretisation's steps and memory grow towards short wavelengths
    and (for steps) low speeds, monotonically, so a box's bounding corners
    (`_bounding_points`) bound all its runs."""
    discretisation = as_discretisation(config["fixed"]["discretisation"])
    travels = {params: travel_m(params)}
    for where, points in box_points:
        history = where.startswith("histories[")  # its run keeps the time histories
        for point, _, corner_params in points:
            inputs, _ = split_row(point)
            if corner_params not in travels:
                travels[corner_params] = corner_travel_m(corner_params, where, point, config)
            travel = travels[corner_params]
            problem = over_budget(
                inputs, discretisation, corner_params, config["budget"], travel, history
            )
            if problem is not None:
                raise ConfigError(f"config {where}: {problem}")


def travel_m(params: ModelParameters, source: str = "fixed.params") -> float:
    """How far the vehicle travels in every run (the rail length less the margins);
    `ConfigError` naming `source`, the config key that set the geometry, if none."""
    try:
        return run_path_m(params)[1]
    except ValueError as error:
        raise ConfigError(f"config {source}: {error}") from error


def corner_travel_m(params: ModelParameters, where: str, corner: dict, config: dict) -> float:
    """`travel_m` of a box's corner; `ConfigError` naming the factors of `where` (e.g.
    `designs.grid.factors.rail.length_m = 20.0`) that leave no travel, not fixed.params."""
    try:
        return run_path_m(params)[1]
    except ValueError as error:
        raise ConfigError(f"config {_travel_source(where, corner, config)}: {error}") from None


def _travel_source(where: str, corner: dict, config: dict) -> str:
    """The factors of a corner that leave no travel on their own (all of those held
    apart from the study's values if none does alone); `fixed.params` if none is."""
    fixed = model_parameters(config)
    moved = {n: v for n, v in corner.items() if is_factor(n) and v != factor_value(n, fixed)}

    def fails(name, value) -> bool:
        try:
            run_path_m(row_parameters(config["fixed"]["params"], split_row({name: value})[1]))
        except ValueError:
            return True
        return False

    culprits = {n: v for n, v in moved.items() if fails(n, v)} or moved
    if not culprits:
        return "fixed.params"
    return ", ".join(
        f"{where if where.endswith(name) else f'{where}.{name}'} = {value!r}"
        for name, value in culprits.items()
    )


def run_cost(
    values: dict,
    discretisation: str,
    params: ModelParameters,
    travel: float,
    history: bool = False,
) -> dict:
    """`run_size` of one scenario: steps and working memory (MiB), with the time histories
    if `history` (a `histories:` entry)."""
    size = run_size(
        discretisation,
        values["depth_mm"] / 1000.0,
        values["wavelength_m"],
        values["speed_kmh"] / KMH_PER_MS,
        params.rail,
        travel,
        supports=params.supports,
        shortest_wavelength_m=shortest_wavelength_m(params.profile),
    )
    memory = size["memory_bytes"] + (history_memory_bytes(size) if history else 0)
    return {"n_steps": size["n_steps"], "memory_mb": memory / 2**20}


def history_memory_mb(config: dict, entry: dict) -> float:
    """The working memory (MiB) of one `histories:` entry's run, its histories kept."""
    params = model_parameters(config)
    values = {name: float(entry[name]) for name in MODEL_INPUTS["vehicle_track"]}
    discretisation = as_discretisation(config["fixed"]["discretisation"])
    return run_cost(values, discretisation, params, travel_m(params), history=True)["memory_mb"]


def _fits(values, discretisation, params, budget, travel, history=False) -> bool:
    cost = run_cost(values, discretisation, params, travel, history)
    return cost["n_steps"] <= budget["max_steps"] and cost["memory_mb"] <= budget["max_memory_mb"]


def over_budget(
    values: dict,
    discretisation: str,
    params: ModelParameters,
    budget: dict,
    travel: float,
    history: bool = False,
) -> str | None:
    """None if one run at `values` (keeping its time histories if `history`) fits
    `budget`, else a line saying what would fit."""
    if _fits(values, discretisation, params, budget, travel, history):
        return None
    cost = run_cost(values, discretisation, params, travel, history)
    at = ", ".join(f"{k} = {v:g}" for k, v in values.items())
    message = (
        f"a run at {at} needs {cost['n_steps']} steps and {cost['memory_mb']:.0f} MiB, over "
        f"budget.max_steps = {budget['max_steps']} / budget.max_memory_mb = "
        f"{budget['max_memory_mb']:g}"
    )
    suggestion = _suggestion(values, discretisation, params, budget, travel, history)
    return f"{message}; {suggestion}"


def _suggestion(values, discretisation, params, budget, travel, history=False) -> str:
    def fits(name, x):
        return _fits(values | {name: x}, discretisation, params, budget, travel, history)

    if fits("wavelength_m", 1e3):
        low, high = values["wavelength_m"], 1e3
        for _ in range(60):
            mid = math.sqrt(low * high)
            low, high = (low, mid) if fits("wavelength_m", mid) else (mid, high)
        return (
            f"the smallest wavelength_m that fits at speed_kmh = {values['speed_kmh']:g} is "
            f"{_round_up(high):g} (or raise the budget)"
        )
    for bound in (MAX_SPEED_KMH, 1e-3):
        if fits("speed_kmh", bound):
            low, high = sorted((values["speed_kmh"], bound))
            for _ in range(60):
                mid = 0.5 * (low + high)
                if fits("speed_kmh", mid) == (bound > values["speed_kmh"]):
                    high = mid
                else:
                    low = mid
            word = "smallest" if bound > values["speed_kmh"] else "largest"
            return f"the {word} speed_kmh that fits is {high if word == 'smallest' else low:.4g}"
    return "no wavelength or speed fits; raise the budget"


def _round_up(x: float) -> float:
    """Up to three significant figures, so that the suggested value itself fits."""
    scale = 10 ** (math.floor(math.log10(x)) - 2)
    return math.ceil(x / scale - 1e-9) * scale
