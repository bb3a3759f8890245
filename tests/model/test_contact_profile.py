"""Contact laws and the corrugation profile."""

import numpy as np
import pytest

from corrugation.model.contact import contact_force
from corrugation.model.profile import corrugation_dip

G = 5.18e-8


def test_hertz_tangent_is_the_derivative_and_matches_linear_at_static_load():
    p0 = 72_963.0
    delta0 = G * p0 ** (2 / 3)
    h = 1e-12
    (p,), (tangent,) = contact_force(np.array([delta0]), "hertz", 0.0, G)
    assert p == pytest.approx(p0, rel=1e-12)
    (pp,), _ = contact_force(np.array([delta0 + h]), "hertz", 0.0, G)
    (pm,), _ = contact_force(np.array([delta0 - h]), "hertz", 0.0, G)
    assert tangent == pytest.approx((pp - pm) / (2 * h), rel=1e-5)
    assert tangent == pytest.approx(1.5 * p0 ** (1 / 3) / G, rel=1e-12)


def test_hertz_carries_no_tension_and_linear_does():
    force, tangent = contact_force(np.array([-1e-5, 0.0]), "hertz", 1e9, G)
    assert (force == 0).all() and (tangent == 0).all()
    force, _ = contact_force(np.array([-1e-5]), "linear", 1e9, G)
    assert force[0] == pytest.approx(-1e4)


def test_corrugation_dip_depth_and_period():
    lam, d = 0.2, 5e-4
    x = np.array([0.0, lam / 2, lam, 3 * lam / 4])
    assert np.allclose(corrugation_dip(x, d, lam), [0.0, d, 0.0, d / 2])
