"""Figures: the fan (Campbell) diagram of a rotating blade, FRF magnitudes, cabin vibration records.

Figures are drawn on :class:`matplotlib.figure.Figure` objects with the Agg canvas, so
nothing here selects a global backend (importing this module leaves ``pyplot`` alone).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .io import save_figure

FIELD_COLOURS = {"flap": "tab:blue", "lag": "tab:green", "torsion": "tab:red"}


def _figure(size: tuple) -> tuple[Figure, object]:
    """A figure on its own Agg canvas, and its axes."""
    fig = Figure(figsize=size)
    FigureCanvasAgg(fig)
    return fig, fig.add_subplot()


def fan_plot(speeds: np.ndarray, modes: list, omega_ref: float, target: str | Path,
             title: str = "", max_per_rev: int = 8) -> None:
    """Draw a fan diagram: frequency against rotor speed with the 1..8/rev lines.

    Parameters
    ----------
    speeds : numpy.ndarray
        Rotor speed over ``omega_ref`` at each sample.
    modes : list of list of Mode
        From :func:`symrotor.modes.fan_diagram`.
    omega_ref : float
        Reference rotor speed, rad/s (the axes are in Hz).
    target : str or Path
        PNG file to write.
    title : str
        Figure title.
    max_per_rev : int
        Highest n/rev line drawn.
    """
    hz = omega_ref / (2 * np.pi)
    freq = np.array([[m.frequency for m in row] for row in modes]) * hz
    fig, ax = _figure((7, 5.5))
    rpm_hz = speeds * hz
    for n in range(1, max_per_rev + 1):
        ax.plot(rpm_hz, n * rpm_hz, color="0.75", lw=0.8, zorder=1)
        ax.annotate(f"{n}/rev", (rpm_hz[-1], n * rpm_hz[-1]), fontsize=7, color="0.45",
                    xytext=(2, 0), textcoords="offset points", va="center")
    ymax = 1.15 * max_per_rev * rpm_hz[-1]
    for k in range(freq.shape[1]):
        ax.plot(rpm_hz, freq[:, k], color="0.4", lw=0.8, zorder=2)
        colours = [FIELD_COLOURS[row[k].field] for row in modes]
        ax.scatter(rpm_hz, freq[:, k], c=colours, s=12, zorder=3)
    for field, colour in FIELD_COLOURS.items():
        ax.scatter([], [], c=colour, s=12, label=field)
    ax.axvline(hz, color="k", ls="--", lw=0.8, label="operating speed")
    ax.set_xlim(0, rpm_hz[-1] * 1.08)
    ax.set_ylim(0, ymax)
    ax.set_xlabel("rotor speed  Omega / 2 pi  [Hz]")
    ax.set_ylabel("natural frequency  [Hz]")
    ax.set_title(title or "Fan diagram (in vacuum)")
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, target, dpi=130)


def frf_plot(freq_hz: np.ndarray, magnitude: np.ndarray, target: str | Path, title: str, unit: str,
             rotor_speed: float, per_rev: tuple = (1, 2, 4)) -> None:
    """Magnitude of a frequency response on a log scale against frequency (Hz), as PNG.

    ``rotor_speed`` (rad/s) places the ``per_rev`` lines.
    """
    fig, ax = _figure((7, 4))
    ax.semilogy(freq_hz, magnitude, lw=1.0)
    rev = rotor_speed / (2 * np.pi)
    for n in per_rev:
        ax.axvline(n * rev, color="0.7", ls=":", lw=0.8)
        ax.annotate(f"{n}/rev", (n * rev, ax.get_ylim()[1]), fontsize=7, color="0.45", va="top")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(f"|H| [{unit}]")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    save_figure(fig, target, dpi=130)


def vibration_plots(t: np.ndarray, acceleration: np.ndarray, freq_hz: np.ndarray, amplitude: np.ndarray,
                    points: tuple, rotor_speed: float, time_target: str | Path, spectrum_target: str | Path,
                    per_rev: tuple = (1, 2, 4, 8)) -> None:
    """Acceleration records and amplitude spectra at fuselage points, one row per point, as PNG.

    Parameters
    ----------
    t : numpy.ndarray
        Times, s.
    acceleration : numpy.ndarray
        (samples, points, 3) x, y, z acceleration, m/s^2.
    freq_hz, amplitude : numpy.ndarray
        Line frequencies, Hz, and (lines, points, 3) peak amplitudes, m/s^2.
    rotor_speed : float
        rad/s; places the ``per_rev`` lines on the spectra.
    """
    rev = rotor_speed / (2 * np.pi)
    for target, spectrum in ((time_target, False), (spectrum_target, True)):
        fig = Figure(figsize=(8, 2.4 * len(points) + 0.6))
        FigureCanvasAgg(fig)
        axes = fig.subplots(len(points), 1, squeeze=False, sharex=True)[:, 0]
        for i, (ax, point) in enumerate(zip(axes, points)):
            for j, d in enumerate("xyz"):
                if spectrum:
                    ax.semilogy(freq_hz, np.maximum(amplitude[:, i, j], 1e-12), lw=0.9, label=d)
                else:
                    ax.plot(t, acceleration[:, i, j], lw=0.8, label=d)
            if spectrum:
                for n in per_rev:
                    ax.axvline(n * rev, color="0.7", ls=":", lw=0.8)
                ax.set_xlim(0, max(per_rev) * rev * 1.25)
            ax.set_ylabel(f"{point} [m/s^2]")
            ax.grid(alpha=0.3, which="both")
            ax.legend(loc="upper right", fontsize=7, ncol=3)
        axes[-1].set_xlabel("frequency [Hz]" if spectrum else "time [s]")
        axes[0].set_title("amplitude spectrum (lines of the record)" if spectrum else "acceleration, mean removed",
                          fontsize=9)
        fig.tight_layout()
        save_figure(fig, target, dpi=120)
