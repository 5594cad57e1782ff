"""Seat vibration: acceleration at cabin points from hub loads, and its ride comfort.

Hub loads of the rotor (hub frame H: x aft, y to the advancing side, z up; the loads the
rotor exerts on the hub) go through the fuselage accelerance of :class:`symrotor.cabin.
CabinTransfer` (the paper's eqs. 3-4) to the three translations x, y, z of named fuselage
points. Two kinds of input:

* **periodic** (a periodic response or a trim): the hub-load harmonics ``F_n`` give the
  acceleration harmonics ``a_n = H_A(n Omega) F_n`` directly;
* **transient** (a time march): the hub-load record over whole revolutions, its mean
  removed, is expanded in a Fourier series (the record taken as one period; a march that
  starts and ends on the periodic orbit makes that periodic extension continuous, so no
  window is needed and none distorts the transient), each line goes through the
  accelerance, and the acceleration record is synthesised back. ``tests/test_vibration.py``
  checks this against an independent time-domain integration of the modal equations.

Ride comfort follows ISO 2631-1 (:mod:`symrotor.comfort`): ``W_k`` on z, ``W_d`` on x and
y, the weighted r.m.s. per direction, the vibration total value and its comfort band.
Units SI: m/s^2, Hz; ``amplitude_g`` in units of the standard gravity.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .cabin import CabinTransfer, hub_load_vector
from .fe.analysis import FRF_MODES
from .comfort import comfort_labels, vibration_total_value, weighted_rms, weighted_rms_signal
from .conventions import G0

#: Translations reported at each point, and the ISO 2631-1 weighting of each.
DIRECTIONS = ("x", "y", "z")
WEIGHTING = {"x": "d", "y": "d", "z": "k"}


@dataclass(frozen=True)
class PointVibration:
    """Vibration of one fuselage point.

    Attributes
    ----------
    point : str
    orders : numpy.ndarray
        Order of each line: the harmonic n of the rotor speed (periodic input), or the
        record's Fourier index k (transient input, line k at k / T_record).
    frequency_hz : numpy.ndarray
        Frequencies of the lines, Hz.
    acceleration : dict
        Complex acceleration per direction at those frequencies, m/s^2 (``F_n`` convention
        of :mod:`symrotor.harmonics`: ``a(t) = sum_n Re(a_n exp(i 2 pi f_n t))`` with the
        phase of harmonic n referred to blade 1 over the tail at t = 0).
    weighted_rms : dict
        ISO 2631-1 weighted r.m.s. per direction, m/s^2.
    total_value : float
        Vibration total value ``a_v``, m/s^2.
    comfort : tuple of str
        Annex C comfort labels of ``a_v``.
    """

    point: str
    orders: np.ndarray
    frequency_hz: np.ndarray
    acceleration: dict
    weighted_rms: dict
    total_value: float
    comfort: tuple

    def harmonics(self, direction: str) -> list[dict]:
        """``[{"n", "frequency_hz", "amplitude_ms2", "amplitude_g", "phase_deg"}]`` of a direction."""
        return [{"n": int(n), "frequency_hz": float(f), "amplitude_ms2": float(abs(a)),
                 "amplitude_g": float(abs(a) / G0), "phase_deg": math.degrees(math.atan2(a.imag, a.real))}
                for n, f, a in zip(self.orders, self.frequency_hz, self.acceleration[direction])]

    def to_json(self) -> dict:
        """JSON block of the point: harmonics per direction, weighted r.m.s., a_v, comfort."""
        return {"point": self.point,
                "harmonics": {d: self.harmonics(d) for d in DIRECTIONS},
                "weighted_rms_ms2": dict(self.weighted_rms), "total_value_ms2": self.total_value,
                "comfort": list(self.comfort)}


def _comfort(point: str, orders: np.ndarray, freq: np.ndarray, acc: dict, rms: dict) -> PointVibration:
    a_v = vibration_total_value(rms["x"], rms["y"], rms["z"])
    return PointVibration(point, np.asarray(orders), freq, acc, rms, a_v, comfort_labels(a_v))


def transfer_for(model, points: list[str], zeta: float, n_modes: int = FRF_MODES) -> CabinTransfer:
    """The accelerance from the hub to the x, y, z translations of ``points``.

    Parameters
    ----------
    model : FuselageModel or path
        The fuselage.
    points : list of str
        Named points (or nodes) of the fuselage.
    zeta : float
        Modal damping ratio of the elastic modes (0 is the paper's undamped eq. 3).
    n_modes : int
        Modes kept (with the residual flexibility of the rest).
    """
    return CabinTransfer(model, [(p, d) for p in points for d in DIRECTIONS], n_modes, zeta)


def periodic_vibration(hub: dict, omega: float, transfer: CabinTransfer, points: list[str],
                       orders: range) -> list[PointVibration]:
    """Acceleration harmonics and comfort at ``points`` from hub-load harmonics.

    Parameters
    ----------
    hub : dict
        Complex harmonics of ``T, H, Y`` (N) and ``Mx, My, Q`` (N m), index n.
    omega : float
        Rotor speed, rad/s (harmonic n is at ``n omega``).
    transfer : CabinTransfer
        With outputs ``(point, direction)`` for every point and x, y, z, in that order
        (:func:`transfer_for`).
    orders : range
        Harmonics to report (n >= 1: the mean is not vibration).
    """
    orders = list(orders)
    w = np.array(orders, dtype=float) * omega
    loads = hub_load_vector(hub)[:, orders]  # (6, n_orders)
    acc = np.einsum("fok,kf->fo", transfer.accelerance(w), loads)  # (n_orders, n_outputs)
    freq = w / (2 * math.pi)
    out = []
    for i, point in enumerate(points):
        per = {d: acc[:, 3 * i + j] for j, d in enumerate(DIRECTIONS)}
        rms = {d: weighted_rms(freq, per[d], WEIGHTING[d]) for d in DIRECTIONS}
        out.append(_comfort(point, np.array(orders), freq, per, rms))
    return out


def record_spectrum(hub_series: dict) -> tuple[np.ndarray, np.ndarray]:
    """Complex Fourier lines (``F_n`` convention, n >= 1) of a hub-load record, its mean removed.

    ``hub_series`` holds equally spaced samples over whole revolutions (the last sample,
    one period after the first, left out). Returns ``(n, lines)`` with lines (6, n_lines)
    in the hub node's DOF order (:func:`symrotor.cabin.hub_load_vector`).
    """
    loads = hub_load_vector(hub_series).T  # (samples, 6)
    spec = np.fft.rfft(loads - loads.mean(axis=0), axis=0) * 2 / len(loads)
    n = np.arange(spec.shape[0])
    if len(loads) % 2 == 0:
        spec[-1] /= 2  # the Nyquist line of a real record is counted once
    return n[1:], spec[1:].T


def transient_vibration(t: np.ndarray, hub_series: dict, transfer: CabinTransfer,
                        points: list[str]) -> tuple[list[PointVibration], np.ndarray, np.ndarray]:
    """Acceleration records, spectra and comfort at ``points`` from a march's hub loads.

    Parameters
    ----------
    t : numpy.ndarray
        Equally spaced times of ``hub_series``, s, over whole revolutions with the last
        sample (one period after the first) left out.
    hub_series : dict
        ``T, H, Y`` (N) and ``Mx, My, Q`` (N m) at ``t``.

    Returns
    -------
    points : list of PointVibration
        Lines at the record's Fourier frequencies ``k / T_record``, their weighted r.m.s.
        (over the record, mean removed) and comfort.
    frequency_hz : numpy.ndarray
    acceleration : numpy.ndarray
        (samples, n_points, 3) acceleration records, m/s^2, mean removed.
    """
    dt = float(t[1] - t[0])
    k, lines = record_spectrum(hub_series)
    freq = k / (len(t) * dt)
    acc = np.einsum("fok,kf->fo", transfer.accelerance(2 * math.pi * freq), lines)  # (n_lines, outputs)
    full = np.zeros((len(freq) + 1, acc.shape[1]), dtype=complex)
    full[1:] = acc
    if len(t) % 2 == 0:
        full[-1] *= 2
    record = np.fft.irfft(full * len(t) / 2, len(t), axis=0)  # (samples, outputs)
    out = []
    for i, point in enumerate(points):
        per = {d: acc[:, 3 * i + j] for j, d in enumerate(DIRECTIONS)}
        rms = {d: float(weighted_rms_signal(record[:, 3 * i + j], 1.0 / dt, WEIGHTING[d]))
               for j, d in enumerate(DIRECTIONS)}
        out.append(_comfort(point, k, freq, per, rms))
    return out, freq, record.reshape(len(t), len(points), 3)
