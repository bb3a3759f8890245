"""The physics of docs/model.md: rail, supports, vehicle, profile and contact."""

from corrugation.model.contact import ContactParameters
from corrugation.model.rail import RailParameters
from corrugation.model.supports import SupportParameters
from corrugation.model.vehicle import VehicleParameters

__all__ = ["ContactParameters", "RailParameters", "SupportParameters", "VehicleParameters"]
