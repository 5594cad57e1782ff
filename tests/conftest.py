"""Shared fixtures: the shipped rotor files and simple parameter sets."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from symrotor.parameters import BladeParameters
from symrotor.shapes import clamped_free_root

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"


@pytest.fixture(scope="session")
def models_dir() -> Path:
    return MODELS


def uniform_blade(flap=0.5, lag=1.5, torsion=8.0, km1=0.0, km2=0.025, omega=1.0,
                  coupling=1.0, root_offset=0.0) -> BladeParameters:
    """Nondimensional uniform blade from first non-rotating frequencies (per rev)."""
    length = 1.0 - root_offset
    b2 = clamped_free_root(1) ** 2
    km_sq = km1**2 + km2**2
    return BladeParameters(
        mass=1.0,
        flap_stiffness=(flap / b2) ** 2 * length**4,
        lag_stiffness=(lag / b2) ** 2 * length**4,
        torsion_stiffness=(2 * torsion * length / np.pi) ** 2 * km_sq,
        km1_sq=km1**2, km2_sq=km2**2, structural_coupling=coupling, precone=0.0,
        omega=omega, pitch_offset=0.0, chord=0.06, lift_slope=2 * np.pi, cd0=0.01,
        air_density=4.24,
    )
