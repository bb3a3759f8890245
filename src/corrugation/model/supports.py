"""Discrete sleeper supports: a mass-less spring and dashpot to ground at every sleeper."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from corrugation.model.rail import RailMesh

__all__ = ["SupportParameters", "support_matrices"]


@dataclass(frozen=True)
class SupportParameters:
    """Support stiffness and damping per sleeper (docs/model.md, "Supports"; not in the paper)."""

    stiffness_n_per_m: float = 1.1e7
    damping_n_s_per_m: float = 2.0e4


def support_matrices(
    mesh: RailMesh, supports: SupportParameters
) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """Support stiffness and damping `(K_s, C_s)` acting on the `w` DOF of sleeper nodes."""
    dofs = 2 * mesh.sleeper_nodes
    n = mesh.n_dof
    ones = np.ones(dofs.size)
    k = sp.csr_matrix((supports.stiffness_n_per_m * ones, (dofs, dofs)), shape=(n, n))
    c = sp.csr_matrix((supports.damping_n_s_per_m * ones, (dofs, dofs)), shape=(n, n))
    return k, c
