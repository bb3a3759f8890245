"""The coupled vehicle-track system of one run: matrices, loads and kinematics.

Both solvers take this object; they differ only in their time loop.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from corrugation.model.contact import linearised_stiffness
from corrugation.model.profile import corrugation_dip
from corrugation.model.rail import RailMesh, rail_matrices, shape_functions
from corrugation.model.supports import support_matrices
from corrugation.model.vehicle import static_wheel_load_n, vehicle_matrices, wheel_offsets_m

__all__ = ["SETTLING_DISTANCE_M", "END_MARGIN_M", "START_MARGIN_M", "TrackSystem", "build_system"]

START_MARGIN_M = 3.0  # rear wheel at x = 3 m at the start
END_MARGIN_M = 3.0  # the run ends when the front wheel reaches x = L - 3 m
SETTLING_DISTANCE_M = 3.0  # travel left out of every extreme


@dataclass(frozen=True)
class TrackSystem:
    """Everything a solver needs for one run, in SI units."""

    mesh: RailMesh
    rail_mass: sp.csr_matrix
    rail_damping: sp.csr_matrix
    rail_stiffness: sp.csr_matrix  # bending plus supports
    vehicle_mass: np.ndarray
    vehicle_damping: np.ndarray
    vehicle_stiffness: np.ndarray
    vehicle_gravity_n: np.ndarray
    wheel_offsets_m: np.ndarray
    law: str
    contact_stiffness_n_per_m: float
    hertz_coefficient: float
    static_wheel_load_n: float
    depth_m: float
    wavelength_m: float
    speed_m_per_s: float
    start_position_m: float  # car body centre at t = 0
    travel_m: float

    @property
    def duration_s(self) -> float:
        return self.travel_m / self.speed_m_per_s

    @property
    def n_rail_dof(self) -> int:
        return self.mesh.n_dof

    @property
    def mid_dof(self) -> int:
        return 2 * self.mesh.node_at(0.5 * self.mesh.rail.length_m)

    def wheel_positions(self, t_s) -> np.ndarray:
        """Wheel positions `x_i(t)` (shape (..., 4)), front to rear."""
        x_v = self.start_position_m + self.speed_m_per_s * np.asarray(t_s, dtype=float)
        return x_v[..., None] + self.wheel_offsets_m

    def roughness(self, x_m) -> np.ndarray:
        return corrugation_dip(x_m, self.depth_m, self.wavelength_m)

    def wheel_interpolation(self, x_wheels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """First rail DOF of each wheel's element and the shape functions, (4,), (4, 4)."""
        first = np.empty(len(x_wheels), dtype=np.int64)
        shapes = np.empty((len(x_wheels), 4))
        for i, x in enumerate(x_wheels):
            element, local = self.mesh.locate(float(x))
            first[i] = 2 * element
            shapes[i] = shape_functions(local, self.mesh.element_length_m)
        return first, shapes

    def rail_under_wheels(self, q_rail: np.ndarray, t_s: float) -> np.ndarray:
        """The rail deflection under each wheel at time `t_s`, `w(x_i) = N(x_i) q_e`."""
        first, shapes = self.wheel_interpolation(self.wheel_positions(t_s))
        return np.array([shapes[i] @ q_rail[first[i] : first[i] + 4] for i in range(4)])

    def contact_matrix(self, x_wheels: np.ndarray) -> sp.csr_matrix:
        """`B` (n_dof x 4): column i maps the state to `b_iᵀ y = z_wi - w(x_i)`."""
        first, shapes = self.wheel_interpolation(x_wheels)
        n_r = self.n_rail_dof
        rows = np.concatenate([(first[:, None] + np.arange(4)).ravel(), n_r + 6 + np.arange(4)])
        cols = np.concatenate([np.repeat(np.arange(4), 4), np.arange(4)])
        vals = np.concatenate([-shapes.ravel(), np.ones(4)])
        return sp.csr_matrix((vals, (rows, cols)), shape=(n_r + 10, 4))


def build_system(params, scenario, elements_per_bay: int, law: str) -> TrackSystem:
    """Assemble the system for `scenario` (a `Scenario`) with model `params`."""
    mesh = RailMesh(params.rail, elements_per_bay)
    m_r, k_r = rail_matrices(mesh)
    k_s, c_s = support_matrices(mesh, params.supports)
    m_v, c_v, k_v, gravity = vehicle_matrices(params.vehicle, scenario.axle_load_t)
    offsets = wheel_offsets_m(params.vehicle)
    p0 = static_wheel_load_n(scenario.axle_load_t)
    start = START_MARGIN_M - offsets[-1]
    travel = (params.rail.length_m - END_MARGIN_M - offsets[0]) - start
    if travel <= SETTLING_DISTANCE_M:
        raise ValueError(
            f"rail length_m = {params.rail.length_m} leaves {travel:.2f} m of travel; "
            f"the vehicle needs more than {SETTLING_DISTANCE_M} m after the margins"
        )
    return TrackSystem(
        mesh=mesh,
        rail_mass=m_r,
        rail_damping=c_s,
        rail_stiffness=(k_r + k_s).tocsr(),
        vehicle_mass=m_v,
        vehicle_damping=c_v,
        vehicle_stiffness=k_v,
        vehicle_gravity_n=gravity,
        wheel_offsets_m=offsets,
        law=law,
        contact_stiffness_n_per_m=linearised_stiffness(params.contact, p0),
        hertz_coefficient=params.contact.hertz_coefficient_m_per_n23,
        static_wheel_load_n=p0,
        depth_m=scenario.depth_m,
        wavelength_m=scenario.wavelength_m,
        speed_m_per_s=scenario.speed_m_per_s,
        start_position_m=start,
        travel_m=travel,
    )
