"""Fuselage analyses: the supported structure, its modes and accelerances, with one policy.

The policy, written once for the command line and the cabin-vibration studies: supported
DOFs are removed before anything else; an accelerance sums at least :data:`FRF_MODES`
modes (the six rigid-body modes included) and, for a free structure, adds the residual
flexibility of the modes left out (:func:`symrotor.fe.frf.residual_flexibility`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .assembly import assemble, reduce_to_active
from .frf import modal_frf, residual_flexibility
from .modal import Modes, natural_modes
from .model import FuselageModel

#: Where a modal damping ratio came from (:func:`modal_damping`).
DAMPING_SOURCES = ("argument", "fuselage file", "default")

#: Modes an accelerance sums; the rest enter through the residual flexibility.
FRF_MODES = 100
#: The frequencies of a fuselage sweep, Hz.
SWEEP_HZ = np.linspace(0.0, 60.0, 1201)


def accelerance_unit(input_direction: str) -> str:
    """Unit of an accelerance per a force (x, y, z) or per a moment (rx, ry, rz)."""
    return "(m/s^2)/N" if input_direction in "xyz" else "(m/s^2)/(N m)"


def modal_damping(model: FuselageModel, given: float | None, default: float) -> tuple[float, str]:
    """The modal damping ratio of an analysis and where it came from.

    ``given`` (a command-line value, already checked) wins, then the file's ``[modal]
    damping``, then the analysis's ``default``. Returns ``(ratio, source)`` with source one
    of :data:`DAMPING_SOURCES`.
    """
    if given is not None:
        return float(given), "argument"
    if model.damping is not None:
        return model.damping, "fuselage file"
    return float(default), "default"


class Accelerance:
    """``H_A(omega)`` between chosen DOFs of a structure by modal superposition (eq. 3).

    Parameters
    ----------
    stiff, mass : scipy.sparse matrix
        K and M of the structure (supports removed).
    modes : Modes
        Its modes, mass-normalised.
    outputs, inputs : list of int
        DOFs (of ``stiff``) of the outputs and of the inputs.
    zeta : float
        Modal damping ratio.
    free : bool
        Whether the structure is free-free: then the residual flexibility of the modes left
        out is added.
    """

    def __init__(self, stiff, mass, modes: Modes, outputs: list, inputs: list, zeta: float = 0.0,
                 free: bool = True) -> None:
        self.modes, self.outputs, self.inputs, self.zeta = modes, outputs, inputs, zeta
        self.residual = residual_flexibility(stiff, mass, modes, outputs, inputs) if free else None

    def __call__(self, omega: np.ndarray) -> np.ndarray:
        """``H_A`` at circular frequencies ``omega`` (rad/s): (n_freq, n_out, n_in), (m/s^2)/N or /(N m)."""
        return modal_frf(self.modes, self.outputs, self.inputs, np.atleast_1d(omega), self.zeta,
                         residual=self.residual)


class FuselageDynamics:
    """Stiffness and mass of a fuselage with its supports removed, and its lowest modes.

    Parameters
    ----------
    model : FuselageModel
    n_modes : int
        Modes computed, the rigid-body modes of a free model included (at most the number
        of free DOFs).

    Attributes
    ----------
    model : FuselageModel
    stiffness, mass : scipy.sparse.csc_matrix
        Over the free DOFs.
    active : numpy.ndarray
        Global index of each free DOF.
    modes : Modes
    """

    def __init__(self, model: FuselageModel, n_modes: int) -> None:
        self.model = model
        stiff, mass = assemble(model)
        active = np.arange(model.n_dof)
        if not model.free:
            stiff, mass, active = reduce_to_active(model, stiff, mass)
            n_modes = min(n_modes, len(active))
        self.stiffness, self.mass, self.active = stiff, mass, active
        self.modes = natural_modes(stiff, mass, model.xyz, n_modes, free=model.free)

    def dof(self, point: str, direction: str) -> int:
        """Index among the free DOFs of a named point (or node) and direction.

        Raises
        ------
        InputError
            If a support holds that DOF.
        """
        dof = self.model.dof(point, direction)
        if not np.isin(dof, self.active):
            raise InputError(self.model.source, "supports", f"{point}:{direction} is held by a support")
        return int(np.searchsorted(self.active, dof))

    def accelerance(self, outputs: list, inputs: list, zeta: float = 0.0, n_modes: int = FRF_MODES) -> Accelerance:
        """The accelerance from ``inputs`` to ``outputs`` (lists of (point, direction)).

        It sums the modes already computed if there are ``n_modes`` of them (or all there
        are), else the lowest ``n_modes``.
        """
        n_modes = min(n_modes, len(self.active))
        modes = self.modes if len(self.modes.omega) >= n_modes else natural_modes(
            self.stiffness, self.mass, self.model.xyz, n_modes, free=self.model.free)
        return Accelerance(self.stiffness, self.mass, modes, [self.dof(*o) for o in outputs],
                           [self.dof(*i) for i in inputs], zeta, free=self.model.free)


@dataclass(frozen=True)
class Sweep:
    """One accelerance over :data:`SWEEP_HZ`.

    Attributes
    ----------
    output, input : tuple
        ``(point, direction)``.
    damping_ratio : float
    modes_used : int
    residual_flexibility : bool
    frequency_hz : numpy.ndarray
    response : numpy.ndarray
        Complex accelerance at each frequency.
    unit : str
    """

    output: tuple
    input: tuple
    damping_ratio: float
    modes_used: int
    residual_flexibility: bool
    frequency_hz: np.ndarray
    response: np.ndarray
    unit: str


@dataclass(frozen=True)
class FuselageSurvey:
    """What ``symrotor fuselage`` reports: the model, its modes and an optional sweep."""

    dynamics: FuselageDynamics
    sweep: Sweep | None


def fuselage_survey(model: FuselageModel, n_modes: int, sweep: tuple | None = None,
                    zeta: float = 0.0) -> FuselageSurvey:
    """Modes of a fuselage and, if ``sweep = (output, input)`` is given, its accelerance 0-60 Hz.

    ``output`` and ``input`` are ``(point, direction)``; ``zeta`` is the modal damping ratio.
    """
    dyn = FuselageDynamics(model, n_modes)
    if sweep is None:
        return FuselageSurvey(dyn, None)
    out, inp = sweep
    h = dyn.accelerance([out], [inp], zeta)
    response = h(2 * np.pi * SWEEP_HZ)[:, 0, 0]
    return FuselageSurvey(dyn, Sweep(out, inp, zeta, len(h.modes.omega), h.residual is not None, SWEEP_HZ,
                                     response, accelerance_unit(inp[1])))
