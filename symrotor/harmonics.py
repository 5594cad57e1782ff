"""Harmonics of periodic signals and the spectral (Fourier) collocation operators.

Convention: a periodic signal over one revolution is written
``f(psi) = sum_n Re(F_n exp(i n psi)) = A_0 + sum_{n>0} A_n cos(n psi + phi_n)`` with
``F_n = A_n exp(i phi_n)``; for ``f = a_n cos(n psi) + b_n sin(n psi)``, ``F_n = a_n - i b_n``.
The phase is referred to a cosine at ``psi = 0`` (blade 1 over the tail).
"""

from __future__ import annotations

import math

import numpy as np


def collocation_points(n_harmonics: int) -> np.ndarray:
    """The ``2H + 1`` equally spaced azimuths, rad, of a time-spectral solution."""
    k = 2 * n_harmonics + 1
    return 2 * np.pi * np.arange(k) / k


def differentiation_matrix(n_harmonics: int) -> np.ndarray:
    """Spectral d/dpsi on the ``2H + 1`` collocation points (exact for harmonics <= H)."""
    n = np.arange(-n_harmonics, n_harmonics + 1)
    psi = collocation_points(n_harmonics)
    basis = np.exp(1j * np.outer(psi, n))
    return np.real(basis @ np.diag(1j * n) @ np.linalg.inv(basis))


def complex_harmonics(samples: np.ndarray, n_max: int | None = None) -> np.ndarray:
    """Complex harmonics ``F_n`` (n = 0..n_max) of samples at equally spaced azimuths.

    Parameters
    ----------
    samples : numpy.ndarray
        Values over one revolution along the first axis (``psi_k = 2 pi k / K``).
    n_max : int, optional
        Highest harmonic returned; default ``(K - 1) // 2``.
    """
    samples = np.asarray(samples, dtype=float)
    k = samples.shape[0]
    n_max = (k - 1) // 2 if n_max is None else n_max
    if n_max > (k - 1) // 2:
        raise ValueError(f"{k} samples resolve harmonics up to {(k - 1) // 2}, not {n_max}")
    spec = np.fft.rfft(samples, axis=0)[: n_max + 1] / k
    spec[1:] *= 2.0
    return spec


def padded_harmonics(samples: np.ndarray, n_max: int) -> np.ndarray:
    """Harmonics 0..n_max of samples, zero above what the samples resolve (a steady signal)."""
    samples = np.asarray(samples, dtype=float)
    have = min(n_max, (samples.shape[0] - 1) // 2)
    out = np.zeros((n_max + 1,) + samples.shape[1:], dtype=complex)
    out[: have + 1] = complex_harmonics(samples, have)
    return out


def evaluate(coeffs: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """Synthesize ``sum_n Re(F_n exp(i n psi))`` at azimuths ``psi`` (first axis of coeffs is n)."""
    n = np.arange(coeffs.shape[0])
    phase = np.exp(1j * np.outer(np.asarray(psi), n))
    return np.real(np.tensordot(phase, coeffs, axes=(1, 0)))


def interpolate(samples: np.ndarray, psi: np.ndarray, spin: float = 1.0) -> tuple[np.ndarray, ...]:
    """A periodic signal and its first two rates per tau at azimuths ``psi``.

    ``samples`` are at the equally spaced azimuths of a revolution (first axis); the rates
    are those of the interpolating Fourier series, with ``d/dtau = spin d/dpsi``.
    """
    coeffs = complex_harmonics(samples)
    deriv = 1j * spin * np.arange(coeffs.shape[0]).reshape((-1,) + (1,) * (coeffs.ndim - 1))
    return tuple(evaluate(coeffs * deriv**k, psi) for k in range(3))


def as_list(coeffs: np.ndarray, scale: float = 1.0) -> list[dict]:
    """``[{"n", "amplitude", "phase_deg"}, ...]`` of a 1-D array of complex harmonics.

    The mean (n = 0) keeps its sign in ``amplitude`` with phase 0.
    """
    out = []
    for n, c in enumerate(np.asarray(coeffs) * scale):
        if n == 0:
            out.append({"n": 0, "amplitude": float(c.real), "phase_deg": 0.0})
        else:
            out.append({"n": n, "amplitude": float(abs(c)), "phase_deg": math.degrees(math.atan2(c.imag, c.real))})
    return out
