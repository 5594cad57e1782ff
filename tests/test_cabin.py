"""Hub loads through the fuselage accelerance (eq. 4)."""

import numpy as np
import pytest

from symrotor.cabin import HUB_DOFS, CabinTransfer, hub_load_vector
from symrotor.fe.assembly import assemble
from symrotor.fe.frf import direct_frf


def test_hub_load_vector_order_and_torque_sign():
    # The rotor exerts M_z = -Q on the hub: Q is the torque the shaft supplies.
    loads = {"T": 3.0, "H": 1.0, "Y": 2.0, "Mx": 4.0, "My": 5.0, "Q": 6.0}
    assert hub_load_vector(loads).tolist() == [1.0, 2.0, 3.0, 4.0, 5.0, -6.0]
    series = {k: np.arange(4.0) * v for k, v in loads.items()}
    assert hub_load_vector(series, 2).tolist() == [2.0, 4.0, 6.0, 8.0, 10.0, -12.0]


def test_cabin_transfer_equals_the_direct_solution(models_dir):
    # With every mode kept the modal accelerance is exact: the wrapper's outputs and its
    # input order (x, y, z, rx, ry, rz at the hub) must reproduce the direct solve.
    model_file = models_dir / "fuselage_truss.toml"
    cabin = CabinTransfer(model_file, [("port", "z"), ("starboard", "z")], n_modes=10**6)
    k, m = assemble(cabin.model)
    omega = 2 * np.pi * np.array([7.07, 28.27])
    direct = direct_frf(k, m, cabin.outputs, [cabin.model.dof("hub", d) for d in HUB_DOFS], omega)
    assert cabin.accelerance(omega) == pytest.approx(direct, rel=1e-7, abs=1e-12)
    loads = np.array([10.0, 0, 0, 0, 100.0, 0])
    assert cabin.acceleration(omega[0], loads) == pytest.approx(direct[0] @ loads, rel=1e-7)
