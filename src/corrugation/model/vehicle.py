"""The 10-DOF half car (paper eq. 1-3, fixed: docs/model.md, "Vehicle").

DOF order `z_c, φ_c, z_t1, φ_t1, z_t2, φ_t2, z_w1, z_w2, z_w3, z_w4`; displacements
positive downward, a pitch positive when the front goes down.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "GRAVITY_M_PER_S2",
    "WHEEL_DOFS",
    "VehicleParameters",
    "car_body_mass_kg",
    "static_wheel_load_n",
    "vehicle_matrices",
    "wheel_offsets_m",
]

GRAVITY_M_PER_S2 = 9.81
WHEEL_DOFS = np.arange(6, 10)
TRANSLATION_DOFS = np.array([0, 2, 4, 6, 7, 8, 9])


@dataclass(frozen=True)
class VehicleParameters:
    """Whole-car values of paper Table 1; the model carries half of each (one rail).

    `car_body_mass_kg` and `car_body_pitch_inertia_kg_m2` are the table's values: a
    run's axle load rescales them (`car_body_mass_kg()` below).
    """

    car_body_mass_kg: float = 49_500.0
    car_body_pitch_inertia_kg_m2: float = 2.15e6
    bogie_mass_kg: float = 3_200.0
    bogie_pitch_inertia_kg_m2: float = 4_000.0
    wheelset_mass_kg: float = 900.0
    secondary_stiffness_n_per_m: float = 1.74e5
    secondary_damping_n_s_per_m: float = 4.50e4
    primary_stiffness_n_per_m: float = 6.33e5
    primary_damping_n_s_per_m: float = 4.08e4
    half_bogie_distance_m: float = 6.25
    half_wheelbase_m: float = 1.25

    @property
    def table_axle_load_t(self) -> float:
        """The axle load implied by the table's masses (14.875 t by default)."""
        total = self.car_body_mass_kg + 2 * self.bogie_mass_kg + 4 * self.wheelset_mass_kg
        return total / 4.0 / 1000.0


def car_body_mass_kg(vehicle: VehicleParameters, axle_load_t: float) -> float:
    """Whole-car body mass for axle load `Q`: `M_c = 4Q - 2m_t - 4m_w` (docs/model.md)."""
    return 4.0 * axle_load_t * 1000.0 - 2 * vehicle.bogie_mass_kg - 4 * vehicle.wheelset_mass_kg


def static_wheel_load_n(axle_load_t: float) -> float:
    """Static wheel load `P_0 = Q g / 2`."""
    return axle_load_t * 1000.0 * GRAVITY_M_PER_S2 / 2.0


def wheel_offsets_m(vehicle: VehicleParameters) -> np.ndarray:
    """Wheel positions relative to the car body centre, front to rear."""
    lc, lt = vehicle.half_bogie_distance_m, vehicle.half_wheelbase_m
    return np.array([lc + lt, lc - lt, -lc + lt, -lc - lt])


def _coupling_matrix(secondary: float, primary: float, lc: float, lt: float) -> np.ndarray:
    """Stiffness (or damping) matrix of the suspension from its spring energy."""
    k2, k1 = secondary, primary
    m = np.zeros((10, 10))
    m[0, 0] = 2 * k2
    m[1, 1] = 2 * k2 * lc**2
    m[0, 2] = m[2, 0] = -k2
    m[0, 4] = m[4, 0] = -k2
    m[1, 2] = m[2, 1] = -k2 * lc
    m[1, 4] = m[4, 1] = +k2 * lc
    for bogie, (z, phi) in enumerate(((2, 3), (4, 5))):
        m[z, z] = k2 + 2 * k1
        m[phi, phi] = 2 * k1 * lt**2
        front, rear = 6 + 2 * bogie, 7 + 2 * bogie
        for wheel, r in ((front, +lt), (rear, -lt)):
            m[wheel, wheel] = k1
            m[z, wheel] = m[wheel, z] = -k1
            m[phi, wheel] = m[wheel, phi] = -k1 * r
    return m


def vehicle_matrices(
    vehicle: VehicleParameters, axle_load_t: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Half-car `(M_v, C_v, K_v, f_gravity)` for axle load `axle_load_t` (tonnes).

    The body's pitch inertia is scaled with its mass (same radius of gyration).
    """
    body = car_body_mass_kg(vehicle, axle_load_t)
    if body <= 0:
        raise ValueError(
            f"axle_load_t = {axle_load_t} gives a car body mass of {body:.0f} kg; "
            f"it must exceed {(2 * vehicle.bogie_mass_kg + 4 * vehicle.wheelset_mass_kg) / 4000} t"
        )
    scale = body / vehicle.car_body_mass_kg
    half = 0.5
    mass = half * np.array(
        [
            body,
            vehicle.car_body_pitch_inertia_kg_m2 * scale,
            vehicle.bogie_mass_kg,
            vehicle.bogie_pitch_inertia_kg_m2,
            vehicle.bogie_mass_kg,
            vehicle.bogie_pitch_inertia_kg_m2,
        ]
        + [vehicle.wheelset_mass_kg] * 4
    )
    lc, lt = vehicle.half_bogie_distance_m, vehicle.half_wheelbase_m
    k = _coupling_matrix(
        half * vehicle.secondary_stiffness_n_per_m,
        half * vehicle.primary_stiffness_n_per_m,
        lc,
        lt,
    )
    c = _coupling_matrix(
        half * vehicle.secondary_damping_n_s_per_m,
        half * vehicle.primary_damping_n_s_per_m,
        lc,
        lt,
    )
    gravity = np.zeros(10)
    gravity[TRANSLATION_DOFS] = mass[TRANSLATION_DOFS] * GRAVITY_M_PER_S2
    return np.diag(mass), c, k, gravity
