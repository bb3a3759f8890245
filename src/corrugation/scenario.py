"""What one run varies, and the checks that reject bad input before any work."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, fields, replace

from corrugation.model.contact import CONTACT_LAWS, ContactParameters
from corrugation.model.rail import RAIL_THEORIES, RailParameters
from corrugation.model.supports import SUPPORT_MODELS, SupportParameters
from corrugation.model.vehicle import VehicleParameters, car_body_mass_kg

__all__ = ["DISCRETISATIONS", "MAX_SPEED_KMH", "ModelParameters", "Scenario"]

MAX_SPEED_KMH = 500.0
DISCRETISATIONS = ("converged", "paper")
# String-valued model parameters and the values each allows.
CHOICE_FIELDS = {("rail", "theory"): RAIL_THEORIES, ("supports", "model"): SUPPORT_MODELS}
# Fields that only act under one choice: (group, choice field, value) -> fields. They are
# left out of a run's identity otherwise, so adding an option keeps every other run's hash.
OPTION_FIELDS = {
    ("rail", "theory", "timoshenko"): ("shear_modulus_pa", "shear_coefficient", "area_m2"),
    ("supports", "model", "single"): ("stiffness_n_per_m", "damping_n_s_per_m"),
    ("supports", "model", "two_layer"): (
        "pad_stiffness_n_per_m",
        "pad_damping_n_s_per_m",
        "sleeper_mass_kg",
        "ballast_stiffness_n_per_m",
        "ballast_damping_n_s_per_m",
    ),
}
# The choices MODEL.md's model makes: their names are left out of its identity too.
DEFAULT_CHOICES = {("rail", "theory"): "euler_bernoulli", ("supports", "model"): "single"}


def _check_value(group: str, name: str, value) -> None:
    """One line naming the field, its value and what is allowed."""
    if (group, name) in CHOICE_FIELDS:
        allowed = CHOICE_FIELDS[group, name]
        if not isinstance(value, str) or value not in allowed:
            raise ValueError(
                f"params.{group}.{name} = {value!r} is unknown; allowed: {', '.join(allowed)}"
            )
        return
    if name == "linear_stiffness_n_per_m" and value is None:
        return
    if (
        isinstance(value, bool)
        or not isinstance(value, int | float)
        or not math.isfinite(value)
        or value <= 0
    ):
        raise ValueError(f"params.{group}.{name} = {value!r} must be a number > 0")


@dataclass(frozen=True)
class ModelParameters:
    """Every fixed parameter of MODEL.md, each overridable."""

    rail: RailParameters = field(default_factory=RailParameters)
    supports: SupportParameters = field(default_factory=SupportParameters)
    vehicle: VehicleParameters = field(default_factory=VehicleParameters)
    contact: ContactParameters = field(default_factory=ContactParameters)

    @classmethod
    def from_dict(cls, overrides: dict | None) -> ModelParameters:
        """Defaults with `overrides` applied, e.g. `{"supports": {"stiffness_n_per_m": 2e7}}`
        or `{"rail": {"theory": "timoshenko"}}`.

        Unknown groups or fields, non-numeric values of numeric fields and unknown values
        of string fields (`rail.theory`, `supports.model`) raise `ValueError`.
        """
        params = cls()
        for group, values in (overrides or {}).items():
            if group not in {f.name for f in fields(cls)}:
                allowed = ", ".join(f.name for f in fields(cls))
                raise ValueError(f"params.{group} is unknown; allowed groups: {allowed}")
            current = getattr(params, group)
            known = {f.name for f in fields(current)}
            for name, value in (values or {}).items():
                if name not in known:
                    raise ValueError(
                        f"params.{group}.{name} is unknown; allowed: {', '.join(sorted(known))}"
                    )
                _check_value(group, name, value)
            params = replace(params, **{group: replace(current, **(values or {}))})
        return params

    def validate(self) -> None:
        """Raise `ValueError` for a field outside what it allows (e.g. set by `replace`)."""
        for group in fields(self):
            values = getattr(self, group.name)
            for f in fields(values):
                _check_value(group.name, f.name, getattr(values, f.name))

    def identity(self) -> dict:
        """What a run's content hash covers of the parameters: `{group: {field: value}}`.

        Two parameter sets that give the same results must give the same dict, so that
        the run cache recognises them (e.g. a study factor held at its default). Fields
        of an option that is off are left out (the Timoshenko rail's shear modulus on an
        Euler-Bernoulli rail, the pad of a single-layer support), and so are the option
        names when they hold MODEL.md's choice: the default model's identity is the one
        it had before the options existed, and its cached runs stay valid.
        """
        identity = asdict(self)
        for (group, name, value), option_fields in OPTION_FIELDS.items():
            if getattr(getattr(self, group), name) != value:
                for key in option_fields:
                    identity[group].pop(key)
        for (group, name), value in DEFAULT_CHOICES.items():
            if identity[group][name] == value:
                identity[group].pop(name)
        return identity


@dataclass(frozen=True)
class Scenario:
    """The four study parameters, in the units engineers quote them in.

    Defaults are the paper's nominal case over a smooth rail.
    """

    depth_mm: float = 0.0
    wavelength_m: float = 0.2
    axle_load_t: float = 14.875
    speed_kmh: float = 100.0

    @property
    def depth_m(self) -> float:
        return self.depth_mm / 1000.0

    @property
    def speed_m_per_s(self) -> float:
        return self.speed_kmh / 3.6

    def validate(self, vehicle: VehicleParameters | None = None) -> None:
        """Raise `ValueError` naming the field, its value and what is allowed."""
        vehicle = vehicle or VehicleParameters()
        for name in ("depth_mm", "wavelength_m", "axle_load_t", "speed_kmh"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ValueError(f"{name} = {value!r} must be a number")
            if not math.isfinite(value):
                raise ValueError(f"{name} = {value} must be finite")
        if self.depth_mm < 0:
            raise ValueError(f"depth_mm = {self.depth_mm} must be >= 0 (0 is a smooth rail)")
        if self.wavelength_m <= 0:
            raise ValueError(f"wavelength_m = {self.wavelength_m} must be > 0")
        if not 0 < self.speed_kmh <= MAX_SPEED_KMH:
            raise ValueError(
                f"speed_kmh = {self.speed_kmh} must be in (0, {MAX_SPEED_KMH:g}] km/h"
            )
        if car_body_mass_kg(vehicle, self.axle_load_t) <= 0:
            least = (2 * vehicle.bogie_mass_kg + 4 * vehicle.wheelset_mass_kg) / 4000.0
            raise ValueError(
                f"axle_load_t = {self.axle_load_t} must exceed {least:g} t "
                "(the bogies and wheelsets alone weigh that much per axle)"
            )


def validate_options(discretisation: str, contact: str) -> None:
    """Reject unknown discretisation or contact names."""
    if discretisation not in DISCRETISATIONS:
        allowed = ", ".join(DISCRETISATIONS)
        raise ValueError(f"discretisation = {discretisation!r} is unknown; allowed: {allowed}")
    if contact not in CONTACT_LAWS:
        raise ValueError(f"contact = {contact!r} is unknown; allowed: {', '.join(CONTACT_LAWS)}")
