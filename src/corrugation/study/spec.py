"""A study's config as typed, frozen parts: `StudySpec` and what it is made of.

`study.load.load_study(raw) -> StudySpec` builds one (schema, checks, then
`study_spec` here). The validated dict stays as `StudySpec.raw`: `run_id` and
`made_from` hash it exactly as before, so a study's run ids and table hashes do not
depend on this module.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from corrugation.names import MODEL_INPUTS
from corrugation.scenario import ModelParameters
from corrugation.solver.discretisation import Discretisation
from corrugation.study.settings import design_base, model_parameters, study_inputs
from corrugation.study.variants import as_discretisation, variant_configs

__all__ = [
    "Budget",
    "Designs",
    "Fixed",
    "GridDesign",
    "History",
    "MorrisDesign",
    "OatDesign",
    "Range",
    "SobolDesign",
    "StudySpec",
    "study_spec",
]


def _frozen(mapping: Mapping) -> dict:
    # A plain dict (a read-only proxy cannot be pickled into a Snakemake job's params);
    # the dataclasses are frozen, their mappings are not to be changed either.
    return dict(mapping)


@dataclass(frozen=True)
class Fixed:
    """The settings every run of a study shares."""

    discretisation: str | Discretisation  # "converged", "paper" or an explicit step
    contact: str  # "linear" or "hertz"
    params: ModelParameters  # `fixed.params` applied to the default model's values


@dataclass(frozen=True)
class Range:
    """A sampled parameter's range: [min, max] in its own unit."""

    min: float
    max: float
    distribution: str = "uniform"  # or "loguniform"


@dataclass(frozen=True)
class OatDesign:
    levels: Mapping[str, tuple]  # input -> the values it is swept over


@dataclass(frozen=True)
class GridDesign:
    factors: Mapping[str, tuple]  # input -> its values; the full factorial is run


@dataclass(frozen=True)
class SobolDesign:
    n: int  # base samples, a power of two
    second_order: bool
    seed: int
    until: Mapping | None = None  # sample until resolved (`study.rounds`), or a fixed n


@dataclass(frozen=True)
class MorrisDesign:
    trajectories: int
    levels: int  # even, >= 2
    seed: int


@dataclass(frozen=True)
class SurrogateDesign:
    method: str  # "pce"
    n: int  # runs of its own space-filling sample
    seed: int
    degree: int


@dataclass(frozen=True)
class Designs:
    """The designs a study runs; a design it does not run is None."""

    oat: OatDesign | None = None
    grid: GridDesign | None = None
    sobol: SobolDesign | None = None
    morris: MorrisDesign | None = None
    surrogate: SurrogateDesign | None = None

    def names(self) -> tuple[str, ...]:
        """The designs that run, in design order."""
        names = ("oat", "grid", "sobol", "morris", "surrogate")
        return tuple(n for n in names if getattr(self, n))


@dataclass(frozen=True)
class History:
    """One `histories:` entry: a run whose time histories are kept."""

    name: str
    inputs: Mapping[str, float]  # the model's four scenario inputs


@dataclass(frozen=True)
class Budget:
    """What a run and a study may cost, checked before any work."""

    max_steps: int
    max_memory_mb: float
    max_runs: int


@dataclass(frozen=True)
class StudySpec:
    """A validated, checked study. `raw` is the validated config dict (defaults
    filled), which the run ids and table hashes are computed from; every other field
    is read from it once here."""

    study: str
    model: str  # "vehicle_track" or "ishigami"
    fixed: Fixed
    parameters: Mapping[str, Range]
    base: Mapping[str, object]  # every input, factors the config omits at `fixed.params`
    inputs: tuple[str, ...]  # the design's input columns (`settings.study_inputs`)
    outputs: tuple[str, ...]
    designs: Designs
    histories: tuple[History, ...]
    calibration: Mapping | None  # the validated `calibration:` section, or None
    variants: Mapping[str, StudySpec]  # each resolved into a study of its own
    shard_size: int
    allow_incomplete_sobol: bool
    paper_check: bool
    budget: Budget
    raw: Mapping = field(repr=False, compare=False)


def study_spec(config: dict) -> StudySpec:
    """The `StudySpec` of a config that has passed the schema and the checks."""
    variants = {name: study_spec(one) for name, one in variant_configs(config).items()}
    fixed = config["fixed"]
    designs = config["designs"]
    budget = config["budget"]
    return StudySpec(
        study=config["study"],
        model=config["model"],
        fixed=Fixed(
            as_discretisation(fixed["discretisation"]), fixed["contact"], model_parameters(config)
        ),
        parameters=_frozen(
            {
                n: Range(s["min"], s["max"], s.get("distribution", "uniform"))
                for n, s in config["parameters"].items()
            }  # fmt: skip
        ),
        base=_frozen(design_base(config)),
        inputs=study_inputs(config),
        outputs=tuple(config["outputs"]),
        designs=_designs(designs),
        histories=tuple(
            History(e["name"], _frozen({n: e[n] for n in MODEL_INPUTS[config["model"]]}))
            for e in config["histories"]
        ),
        calibration=config.get("calibration"),
        variants=_frozen(variants),
        shard_size=config["shard_size"],
        allow_incomplete_sobol=config["allow_incomplete_sobol"],
        paper_check=bool(config.get("paper_check", False)),
        budget=Budget(budget["max_steps"], budget["max_memory_mb"], budget["max_runs"]),
        raw=config,
    )


def _designs(designs: dict) -> Designs:
    def values(mapping: dict) -> Mapping[str, tuple]:
        return _frozen({name: tuple(v) for name, v in mapping.items()})

    oat, grid = designs.get("oat"), designs.get("grid")
    sobol, morris = designs.get("sobol"), designs.get("morris")
    surrogate = designs.get("surrogate")
    return Designs(
        oat=OatDesign(values(oat["levels"])) if oat else None,
        grid=GridDesign(values(grid["factors"])) if grid else None,
        sobol=SobolDesign(sobol["n"], sobol["second_order"], sobol["seed"], sobol.get("until"))
        if sobol
        else None,
        morris=MorrisDesign(morris["trajectories"], morris["levels"], morris["seed"])
        if morris
        else None,
        surrogate=SurrogateDesign(
            surrogate["method"], surrogate["n"], surrogate["seed"], surrogate["degree"]
        )
        if surrogate
        else None,
    )
