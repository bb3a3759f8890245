"""What one run varies, and the checks that reject bad input before any work."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, fields, replace

from corrugation.model.contact import CONTACT_LAWS, ContactParameters
from corrugation.model.rail import RailParameters
from corrugation.model.supports import SupportParameters
from corrugation.model.vehicle import VehicleParameters, car_body_mass_kg

__all__ = ["DISCRETISATIONS", "MAX_SPEED_KMH", "ModelParameters", "Scenario"]

MAX_SPEED_KMH = 500.0
DISCRETISATIONS = ("converged", "paper")


@dataclass(frozen=True)
class ModelParameters:
    """Every fixed parameter of docs/model.md, each overridable."""

    rail: RailParameters = field(default_factory=RailParameters)
    supports: SupportParameters = field(default_factory=SupportParameters)
    vehicle: VehicleParameters = field(default_factory=VehicleParameters)
    contact: ContactParameters = field(default_factory=ContactParameters)

    @classmethod
    def from_dict(cls, overrides: dict | None) -> ModelParameters:
        """Defaults with `overrides` applied, e.g. `{"supports": {"stiffness_n_per_m": 2e7}}`.

        Unknown groups or fields, and non-numeric values, raise `ValueError`.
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
                optional = name == "linear_stiffness_n_per_m" and value is None
                if not optional and (
                    isinstance(value, bool)
                    or not isinstance(value, int | float)
                    or not math.isfinite(value)
                    or value <= 0
                ):
                    raise ValueError(f"params.{group}.{name} = {value!r} must be a number > 0")
            params = replace(params, **{group: replace(current, **(values or {}))})
        return params

    def identity(self) -> dict:
        """What a run's content hash covers of the parameters: `{group: {field: value}}`.

        Two parameter sets that give the same results must give the same dict, so that
        the run cache recognises them (e.g. a study factor held at its default).
        """
        return asdict(self)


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
    """Reject unknown discretisation or contact names; an explicit step and mesh
    (`solver.discretisation.Discretisation`) needs a step > 0 and a whole number of
    elements per bay >= 1."""
    if hasattr(discretisation, "dt_target_s"):
        step, per_bay = discretisation.dt_target_s, discretisation.elements_per_bay
        if not (step > 0 and isinstance(per_bay, int) and per_bay >= 1):
            raise ValueError(
                f"discretisation = {discretisation!r}: dt_target_s must be > 0 and "
                "elements_per_bay a whole number >= 1"
            )
    elif discretisation not in DISCRETISATIONS:
        allowed = ", ".join(DISCRETISATIONS)
        raise ValueError(f"discretisation = {discretisation!r} is unknown; allowed: {allowed}")
    if contact not in CONTACT_LAWS:
        raise ValueError(f"contact = {contact!r} is unknown; allowed: {', '.join(CONTACT_LAWS)}")
