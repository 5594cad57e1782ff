"""The qualitative statements of the paper's results section, each decided from our numbers.

Every statement is one small function over the CSV files the study scripts write
(``studies/*.py --out DIR``); its rule is written beside it (the ``rule`` text of its
registration, printed with the verdict) and is the function's body. A statement is
*reproduced* when the rule holds on our numbers, *not reproduced* when it does not, and
*not checked* when a file it reads is missing (a study not run, e.g. under ``--only``).
No verdict is stored anywhere: each is computed from the files on every call.

The paper's claims are paraphrased, with the figure or table they refer to.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

__all__ = ["REPRODUCED", "NOT_REPRODUCED", "NOT_CHECKED", "RULES", "Rule", "Statement", "Tables", "check_statements"]

REPRODUCED = "reproduced"
NOT_REPRODUCED = "not reproduced"
NOT_CHECKED = "not checked"

#: The rotor speed of the paper's Table 2, rad/s: where the n/rev lines of the spectra are.
OMEGA = 44.4
#: Upper edge of the "low-frequency" band of the gust spectra, Hz (below the 4/rev line, 28.3 Hz).
LOW_BAND_HZ = 20.0
#: The paper's Tables 5-6 (vertical acceleration, g), by (mu, n/rev): (port, starboard).
PAPER_TABLES = {(0.05, 1): (0.01480, 0.0152), (0.05, 4): (0.0009, 0.0009),
                (0.15, 1): (0.0144, 0.0143), (0.15, 4): (0.0321, 0.0324)}


class MissingTable(LookupError):
    """A CSV file a rule reads was not written (its study was not run or failed)."""


class Tables:
    """The CSV files of a run directory, read once each as columns of numbers (or text).

    Parameters
    ----------
    out : Path
        The directory the studies wrote into.
    fresh : set of str, optional
        The files this run wrote: any other file there (an earlier run's) is taken as missing.
    """

    def __init__(self, out: Path, fresh: set[str] | None = None) -> None:
        self.out = Path(out)
        self.fresh = fresh
        self._cache: dict[str, dict[str, np.ndarray]] = {}

    def __call__(self, name: str) -> dict[str, np.ndarray]:
        """The columns of ``name`` (a CSV file in the directory) by header.

        Raises
        ------
        MissingTable
            If the file is not there.
        """
        if name not in self._cache:
            path = self.out / name
            if not path.is_file() or (self.fresh is not None and name not in self.fresh):
                raise MissingTable(name)
            with open(path, newline="", encoding="utf-8") as fh:
                rows = list(csv.reader(fh))
            self._cache[name] = {h: _column([r[j] for r in rows[1:]]) for j, h in enumerate(rows[0])}
        return self._cache[name]


def _column(cells: list[str]) -> np.ndarray:
    """A column as floats when every non-empty cell parses (empty cells NaN), else as text."""
    try:
        return np.array([float(c) if c != "" else math.nan for c in cells])
    except ValueError:
        return np.array(cells, dtype=object)


@dataclass(frozen=True)
class Rule:
    """A statement of the paper and the rule that decides it.

    Attributes
    ----------
    key : str
        Short identifier.
    source : str
        Where the paper says it (figure, table, section).
    claim : str
        The statement, paraphrased.
    rule : str
        How our numbers decide it.
    decide : callable
        ``decide(tables) -> (holds, numbers)``.
    """

    key: str
    source: str
    claim: str
    rule: str
    decide: Callable[[Tables], tuple[bool, dict]]


@dataclass(frozen=True)
class Statement:
    """A statement with its verdict and the numbers that decided it (JSON: the fields)."""

    key: str
    source: str
    claim: str
    rule: str
    verdict: str
    numbers: dict
    note: str = ""

    def numbers_text(self) -> str:
        """The numbers as ``name = value`` pairs (or the reason the statement was not checked)."""
        if self.verdict == NOT_CHECKED:
            return self.note
        return "; ".join(f"{k} = {_value_text(v)}" for k, v in self.numbers.items())

    def to_json(self) -> dict:
        return {"key": self.key, "source": self.source, "claim": self.claim, "rule": self.rule,
                "verdict": self.verdict, "numbers": self.numbers, "note": self.note}


#: Every statement, in the order of the paper's results section.
RULES: list[Rule] = []


def statement(key: str, source: str, claim: str, rule: str):
    """Register the decorated ``decide(tables) -> (holds, numbers)`` as the rule of a statement."""
    def register(decide: Callable[[Tables], tuple[bool, dict]]):
        RULES.append(Rule(key, source, claim, rule, decide))
        return decide
    return register


def check_statements(out: Path, fresh: set[str] | None = None) -> list[Statement]:
    """Every statement of :data:`RULES` decided from the CSV files in ``out`` (only those in
    ``fresh``, the files of this run, when given)."""
    tables = Tables(out, fresh)
    return [_decided(r, tables) for r in RULES]


def _decided(r: Rule, tables: Tables) -> Statement:
    try:
        holds, numbers = r.decide(tables)
    except MissingTable as exc:
        return Statement(r.key, r.source, r.claim, r.rule, NOT_CHECKED, {}, f"{exc.args[0]} was not written by this run")
    numbers = {k: _rounded(v) for k, v in numbers.items()}
    return Statement(r.key, r.source, r.claim, r.rule, REPRODUCED if holds else NOT_REPRODUCED, numbers)


def _value_text(v) -> str:
    if isinstance(v, list):
        return "[" + ", ".join(_value_text(x) for x in v) + "]"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def _rounded(v):
    """A number for the report: a Python float to 4 significant digits (or an int, text, list)."""
    if isinstance(v, (list, tuple)):
        return [_rounded(x) for x in v]
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(f"{float(v):.4g}") if math.isfinite(v) else None
    return v


# -- Fig. 2 -------------------------------------------------------------------------------

@statement("frf_modal_density", "Fig. 2",
           "The hub-vertical-force to port-vertical-acceleration FRF of the truss shows a high modal density.",
           "at least 8 resonances (local maxima of |H|) in 0-60 Hz, i.e. on average more than one per 1/rev "
           "interval (7.07 Hz)")
def frf_modal_density(t: Tables) -> tuple[bool, dict]:
    frf = t("fig02_frf.csv")
    f, m = frf["frequency_hz"], frf["magnitude_m_s2_per_N"]
    peaks = np.flatnonzero((m[1:-1] > m[:-2]) & (m[1:-1] > m[2:])) + 1
    peaks = peaks[(f[peaks] > 0) & (f[peaks] < 60.0)]
    return len(peaks) >= 8, {"resonances_0_60_hz": len(peaks),
                             "mean_spacing_hz": 60.0 / len(peaks) if len(peaks) else math.inf}


# -- Figs 3-4: one blade's root vertical shear ----------------------------------------------

def _shear(t: Tables, rotor: str) -> tuple[np.ndarray, np.ndarray]:
    """mu and the harmonic amplitudes (rows: mu, columns: n = 0, 1, ...) of one blade's S_z."""
    fig = 3 if rotor == "rotor2" else 4
    table = t(f"fig{fig:02d}_root_shear_{rotor}.csv")
    cols = sorted((k for k in table if k.startswith("S_z_")), key=lambda k: int(k.split("_")[2]))
    return table["mu"], np.column_stack([table[k] for k in cols])


def _dominant(t: Tables, rotor: str) -> tuple[bool, dict]:
    mu, amp = _shear(t, rotor)
    largest = np.argmax(amp[:, 1:], axis=1) + 1
    ratio = amp[:, 1] / np.max(amp[:, 2:], axis=1)
    return bool(np.all(ratio >= 1.1)), {"mu": list(mu), "largest_harmonic": list(largest),
                                        "ratio_1rev_to_next": list(ratio)}


def _grows(t: Tables, rotor: str) -> tuple[bool, dict]:
    mu, amp = _shear(t, rotor)
    order = np.argsort(mu)
    s1 = amp[order, 1]
    return bool(np.all(np.diff(s1) > 0)), {"mu": list(mu[order]), "S_z_1rev_N": list(s1),
                                          "ratio_to_lowest_mu": list(s1 / s1[0])}


DOMINANT_RULE = "at every mu, the 1/rev exceeds every other harmonic n >= 1 by at least 10 % (a tie is not dominance)"
GROWS_RULE = "the 1/rev amplitude rises at each step of mu (0.05 -> 0.10 -> 0.15)"


def _register_shear(rotor: str) -> None:
    """The two statements of Fig. 3 (``rotor2``) or Fig. 4 (``rotor4``): 1/rev dominant, and growing."""
    fig, blades = (3, 2) if rotor == "rotor2" else (4, 4)
    statement(f"shear_1rev_dominant_{blades}blade", f"Fig. {fig}",
              f"One blade's root vertical shear of the {blades}-bladed rotor is dominated by its 1/rev harmonic.",
              DOMINANT_RULE)(lambda t: _dominant(t, rotor))
    statement(f"shear_grows_{blades}blade", f"Fig. {fig}",
              f"The {blades}-bladed rotor's root vertical shear grows with the flight speed (advance ratio).",
              GROWS_RULE)(lambda t: _grows(t, rotor))


_register_shear("rotor2")
_register_shear("rotor4")


# -- Figs 5-6: thrust of the asymmetric rotor -------------------------------------------------

def _thrust(t: Tables, mu: float) -> tuple[np.ndarray, np.ndarray]:
    """|T| harmonics (n = 0, 1, ...) of the identical-blade and the asymmetric rotor at ``mu``."""
    fig = 5 if mu < 0.1 else 6
    table = t(f"fig{fig:02d}_thrust_asym_mu{round(mu * 100):03d}.csv")
    return table["T_symmetric_N"], table["T_asymmetric_N"]


@statement("symmetric_only_pN", "Figs 5-6",
           "With four identical blades only the pN/rev (4, 8, ...) thrust harmonics are non-zero.",
           "at mu = 0.05 and 0.15, every identical-blade thrust harmonic n >= 1 not a multiple of 4 is below "
           "1e-6 of the 4/rev")
def symmetric_only_pn(t: Tables) -> tuple[bool, dict]:
    worst = []
    for mu in (0.05, 0.15):
        sym, _ = _thrust(t, mu)
        others = [sym[n] for n in range(1, len(sym)) if n % 4]
        worst.append(max(others) / sym[4])
    return max(worst) < 1e-6, {"largest_non_4p_over_4rev_mu005": worst[0], "largest_non_4p_over_4rev_mu015": worst[1]}


@statement("asymmetry_brings_1rev_thrust", "Figs 5-6",
           "A blade with 2.5 % more lift slope brings a significant 1/rev thrust harmonic, which identical blades "
           "cancel; the same at mu = 0.15.",
           "at both mu the asymmetric 1/rev exceeds 1000 x the identical-blade 1/rev, and at mu = 0.05 it is at "
           "least 10 % of the asymmetric 4/rev")
def asymmetry_1rev_thrust(t: Tables) -> tuple[bool, dict]:
    (s5, a5), (s15, a15) = _thrust(t, 0.05), _thrust(t, 0.15)
    holds = a5[1] > 1e3 * s5[1] and a15[1] > 1e3 * s15[1] and a5[1] >= 0.1 * a5[4]
    return bool(holds), {"T_1rev_asym_mu005_N": a5[1], "T_1rev_sym_mu005_N": s5[1], "T_4rev_asym_mu005_N": a5[4],
                         "T_1rev_asym_mu015_N": a15[1], "T_1rev_sym_mu015_N": s15[1]}


@statement("thrust_ratio_falls", "Figs 5-6",
           "The ratio of the 1/rev to the 4/rev thrust harmonic is much smaller at mu = 0.15 than at 0.05: the "
           "asymmetry matters less for the vibratory loads at the higher speed.",
           "asymmetric |T_1| / |T_4| at mu = 0.15 is less than half of that at mu = 0.05")
def thrust_ratio_falls(t: Tables) -> tuple[bool, dict]:
    (_, a5), (_, a15) = _thrust(t, 0.05), _thrust(t, 0.15)
    r5, r15 = a5[1] / a5[4], a15[1] / a15[4]
    return r15 < 0.5 * r5, {"ratio_1rev_4rev_mu005": r5, "ratio_1rev_4rev_mu015": r15, "fall_factor": r5 / r15}


# -- Figs 7-10: Argand diagrams ---------------------------------------------------------------

PAPER_4REV_SEGMENTS = ("S_x 3/rev", "S_x 5/rev", "S_z 4/rev", "N_F 3/rev", "N_F 5/rev")


@statement("argand_4rev_segments", "Figs 7-8",
           "The symmetric rotor's 4/rev cabin acceleration is the sum of the 3 and 5/rev root lag shear, the "
           "4/rev root flap shear and the 3 and 5/rev root flap moment contributions.",
           "each of those five blade-root harmonics is a drawn segment (at least 1e-4 of the largest) of the "
           "port and starboard diagrams at mu = 0.05 and 0.15")
def argand_4rev_segments(t: Tables) -> tuple[bool, dict]:
    missing, extra = [], set()
    for fig in (7, 8):
        table = t(f"fig{fig:02d}_argand.csv")
        for point in ("port", "starboard"):
            labels = {lab for p, lab in zip(table["point"], table["blade-root harmonic"]) if p == point}
            missing += [f"Fig {fig} {point}: {s}" for s in PAPER_4REV_SEGMENTS if s not in labels]
            extra |= labels - set(PAPER_4REV_SEGMENTS)
    return not missing, {"missing": missing, "other_segments": sorted(extra)}


# -- Tables 5-6: cabin vertical acceleration --------------------------------------------------

def _cabin(t: Tables) -> dict[tuple[float, str, int], tuple[float, float]]:
    """(mu, rotor "sym"/"asym", n/rev) -> (port, starboard) vertical acceleration, g."""
    table = t("table05_06_cabin.csv")
    return {(round(float(m), 2), str(r), int(n)): (float(p), float(s))
            for m, r, n, p, s in zip(table["mu"], table["rotor"], table["n/rev"], table["port g (ours)"],
                                     table["starboard g (ours)"])}


def _ratios(t: Tables, top: tuple[float, int], bottom: tuple[float, int]) -> tuple[list, list]:
    """The asymmetric rotor's level at ``top`` over that at ``bottom`` (each ``(mu, n/rev)``), port
    and starboard: ours, and the paper's (Tables 5-6)."""
    c = _cabin(t)
    ours = [c[(top[0], "asym", top[1])][j] / c[(bottom[0], "asym", bottom[1])][j] for j in (0, 1)]
    return ours, [PAPER_TABLES[top][j] / PAPER_TABLES[bottom][j] for j in (0, 1)]


@statement("cabin_1rev_significant", "Figs 9-10, Tables 5-6",
           "With the asymmetric rotor the cabin vibrates significantly at 1/rev as well as at 4/rev.",
           "at both mu and both points the asymmetric rotor's 1/rev is at least 10 % of its 4/rev and over "
           "1000 x the identical-blade 1/rev")
def cabin_1rev_significant(t: Tables) -> tuple[bool, dict]:
    c, holds, numbers = _cabin(t), True, {}
    for mu in (0.05, 0.15):
        for j, point in enumerate(("port", "starboard")):
            a1, a4, s1 = c[(mu, "asym", 1)][j], c[(mu, "asym", 4)][j], c[(mu, "sym", 1)][j]
            holds &= a1 >= 0.1 * a4 and a1 > 1e3 * s1
            numbers[f"{point}_1rev_over_4rev_mu{round(mu * 100):03d}"] = a1 / a4
    return bool(holds), numbers


@statement("cabin_4rev_unchanged", "Figs 7-10, Tables 5-6",
           "The 4/rev cabin acceleration is not appreciably altered by the asymmetry.",
           "at both mu and both points the asymmetric rotor's 4/rev differs from the identical-blade 4/rev by "
           "less than 5 %")
def cabin_4rev_unchanged(t: Tables) -> tuple[bool, dict]:
    c = _cabin(t)
    change = {f"{point}_mu{round(mu * 100):03d}_percent": 100 * (c[(mu, "asym", 4)][j] / c[(mu, "sym", 4)][j] - 1)
              for mu in (0.05, 0.15) for j, point in enumerate(("port", "starboard"))}
    return max(abs(v) for v in change.values()) < 5.0, change


@statement("cabin_4rev_grows", "Tables 5-6",
           "The 4/rev cabin level, driven by the flight speed, grows with the advance ratio (the paper says "
           "proportional; its own tables grow 36 x for 3 x in mu).",
           "the asymmetric rotor's 4/rev at mu = 0.15 exceeds that at 0.05 at both points")
def cabin_4rev_grows(t: Tables) -> tuple[bool, dict]:
    ratio, paper = _ratios(t, (0.15, 4), (0.05, 4))
    return min(ratio) > 1.0, {"ratio_mu015_to_mu005_port_starboard": ratio, "paper_ratio": paper}


@statement("cabin_1rev_independent_of_mu", "Tables 5-6",
           "The 1/rev cabin level due to the asymmetry, driven by the rotation, is almost unaffected by the "
           "advance ratio.",
           "the 1/rev at mu = 0.15 is within 25 % of that at mu = 0.05 at both points")
def cabin_1rev_independent(t: Tables) -> tuple[bool, dict]:
    ratio, paper = _ratios(t, (0.15, 1), (0.05, 1))
    return max(abs(r - 1) for r in ratio) <= 0.25, {"ratio_mu015_to_mu005_port_starboard": ratio,
                                                   "paper_ratio": paper}


@statement("cabin_1rev_exceeds_4rev_low_mu", "Tables 5-6 (and the concluding remarks)",
           "At mu = 0.05 the 1/rev level from the asymmetry is larger than the 4/rev one.",
           "the asymmetric rotor's 1/rev exceeds its 4/rev at mu = 0.05 at both points")
def cabin_1rev_exceeds_4rev(t: Tables) -> tuple[bool, dict]:
    ratio, paper = _ratios(t, (0.05, 1), (0.05, 4))
    return min(ratio) > 1.0, {"ratio_1rev_4rev_port_starboard": ratio, "paper_ratio": paper}


@statement("cabin_levels_magnitude", "Tables 5-6 (values)",
           "The tabulated vertical accelerations (g) themselves.",
           "each of our eight values (1 and 4/rev, port and starboard, mu = 0.05 and 0.15) is within a factor "
           "of 2 of the paper's")
def cabin_levels_magnitude(t: Tables) -> tuple[bool, dict]:
    c = _cabin(t)
    numbers = {f"{point}_{n}rev_mu{round(mu * 100):03d}_ours_over_paper": c[(mu, "asym", n)][j] / PAPER_TABLES[(mu, n)][j]
               for (mu, n) in PAPER_TABLES for j, point in enumerate(("port", "starboard"))}
    return all(0.5 <= v <= 2.0 for v in numbers.values()), numbers


# -- Fig. 11: tip flap through a vertical gust ------------------------------------------------

@statement("gust_moves_tip", "Fig. 11",
           "A vertical gust visibly changes the blade tip flap deflection.",
           "the peak-to-peak tip w/R from the gust's onset on is at least 1.2 x that before it")
def gust_moves_tip(t: Tables) -> tuple[bool, dict]:
    table = t("fig11_gust_tip.csv")
    w, gust = table["w_tip_over_R_blade1"], table["gust_m_s"]
    during = gust > 0
    before, after = np.ptp(w[~during]), np.ptp(w[during])
    return after >= 1.2 * before, {"ptp_before": before, "ptp_from_onset": after, "ratio": after / before}


# -- Figs 12-15: cabin spectra through gusts --------------------------------------------------

def _spectrum_levels(t: Tables, fig: int) -> tuple[float, float, float]:
    """Peak below :data:`LOW_BAND_HZ`, its frequency, and the amplitude at the 4/rev line (m/s^2)."""
    table = t(f"fig{fig:02d}_gust_spectrum.csv")
    f, a = table["frequency_hz"], table["port_z_m_s2"]
    low = (f > 0) & (f < LOW_BAND_HZ)
    k = np.argmax(np.where(low, a, -np.inf))
    four = a[np.argmin(np.abs(f - 4 * OMEGA / (2 * math.pi)))]
    return float(a[k]), float(f[k]), float(four)


def _low_above_4rev(t: Tables, figs: tuple[int, int]) -> tuple[bool, dict]:
    numbers, holds = {}, True
    for fig, mu in zip(figs, ("mu005", "mu015")):
        low, f_low, four = _spectrum_levels(t, fig)
        holds &= low > four
        numbers.update({f"low_peak_{mu}_m_s2": low, f"low_peak_{mu}_hz": f_low, f"at_4rev_{mu}_m_s2": four,
                        f"low_over_4rev_{mu}": low / four})
    return bool(holds), numbers


LOW_RULE = (f"at mu = 0.05 and 0.15 the largest line below {LOW_BAND_HZ:g} Hz of the port vertical spectrum "
            "exceeds the line at 4/rev (28.3 Hz)")


@statement("vertical_gust_low_frequency", "Figs 12-13",
           "A vertical gust brings low-frequency cabin vibration, even above the 4/rev (fundamental) line.", LOW_RULE)
def vertical_gust_low(t: Tables) -> tuple[bool, dict]:
    return _low_above_4rev(t, (12, 13))


@statement("vertical_gust_stronger_low_mu", "Figs 12-13",
           "The low-frequency vibration from the vertical gust is stronger at the lower advance ratio.",
           f"the largest line below {LOW_BAND_HZ:g} Hz is higher at mu = 0.05 than at 0.15")
def vertical_gust_stronger(t: Tables) -> tuple[bool, dict]:
    low5, low15 = _spectrum_levels(t, 12)[0], _spectrum_levels(t, 13)[0]
    return low5 > low15, {"low_peak_mu005_m_s2": low5, "low_peak_mu015_m_s2": low15, "ratio": low5 / low15}


@statement("horizontal_gust_low_frequency", "Figs 14-15",
           "A front horizontal gust (ten times the vertical amplitude) gives a similar response: low-frequency "
           "vibration above the 4/rev line.", LOW_RULE)
def horizontal_gust_low(t: Tables) -> tuple[bool, dict]:
    return _low_above_4rev(t, (14, 15))


@statement("horizontal_gust_weaker", "Figs 14-15",
           "The vertical acceleration from the horizontal gust is weaker than that from the vertical gust.",
           f"at both mu the largest line below {LOW_BAND_HZ:g} Hz is lower for the horizontal gust than for the "
           "vertical one")
def horizontal_gust_weaker(t: Tables) -> tuple[bool, dict]:
    ratio = [_spectrum_levels(t, h)[0] / _spectrum_levels(t, v)[0] for h, v in ((14, 12), (15, 13))]
    return max(ratio) < 1.0, {"horizontal_over_vertical_mu005": ratio[0], "horizontal_over_vertical_mu015": ratio[1]}
