"""One check per study family: the paper's numbers and claims, or a closed form, on the
paper-size models (the shipped rotor, case and fuselage files), as the studies compute them.
"""

import math
from dataclasses import replace
from functools import lru_cache

import numpy as np
import pytest

from symrotor.models import build_blade_model
from symrotor.cabin import CabinTransfer, hub_load_vector
from symrotor.cases import load_case
from symrotor.conventions import G0
from symrotor.fe.assembly import assemble
from symrotor.fe.frf import direct_frf
from symrotor.harmonics import interpolate
from symrotor.march import march, periodic_start
from symrotor.modes import natural_modes
from symrotor.response import solve_periodic
from symrotor.rotordata import load_rotor
from symrotor.trim import solve_trim

from conftest import MODELS, lossless, power_balance, rigid_body_accelerance
from test_rotating_blade import WRIGHT_1982

pytestmark = pytest.mark.slow

CASES = MODELS / "cases"
OMEGA = 44.4  # rad/s, the paper's Table 2
TABLE4 = {  # the paper's Table 4: theta0, theta1c, theta1s, deg
    ("rotor2", 0.05): (15.0, 0.26, -1.32), ("rotor2", 0.10): (15.0, 0.54, -2.70),
    ("rotor2", 0.15): (15.0, 0.87, -4.70), ("rotor4", 0.05): (9.70, 0.26, -1.32),
    ("rotor4", 0.10): (10.2, 0.54, -2.70), ("rotor4", 0.15): (10.8, 0.85, -4.17),
}
MUS = (0.05, 0.10, 0.15)


def _name(rotor, mu, kind=""):
    return f"{rotor}_{kind}mu{round(mu * 100):03d}"


@lru_cache(maxsize=None)
def periodic(name):
    """The periodic response of a shipped case at its (Table 4) controls."""
    return solve_periodic(load_case(CASES / f"{name}.toml"))


@lru_cache(maxsize=None)
def trimmed(name):
    """The shipped case trimmed as its [trim] says (Table 4's collective, zero hub moments)."""
    case = load_case(CASES / f"{name}.toml")
    return solve_trim(case, case.trim)


@lru_cache(maxsize=None)
def cabin(truss="fuselage_truss.toml"):
    """Port and starboard vertical accelerance of a truss (the figures' studies use the first)."""
    return CabinTransfer(MODELS / truss, [("port", "z"), ("starboard", "z")])


# -- blade frequencies (studies/blade_frequencies.py) ----------------------------------------
def test_blade_frequencies_against_wright_and_the_torsion_closed_form():
    rotor = load_rotor(MODELS / "rotor_4blade.toml")
    model = build_blade_model(rotor.discretisation)
    p = rotor.parameters(0).vector()
    # First flap at zero pitch: the rotating uniform cantilever at rotation parameter
    # lambda = 3.5160 / 0.5 = 7.032 (the paper's 0.5/rev non-rotating frequency), from Wright
    # et al. (1982) rows 7 (8.2996) and 8 (WRIGHT_1982), interpolated in lambda^2 as the
    # Southwell form w^2 = w0^2 + K lambda^2 suggests. Ritz with three modes converges from
    # above and is 0.07 % high (docs/theory.md sec. 7): within 0.15 %, and above.
    lam = 3.5160 / 0.5
    w7, w8 = 8.2996, WRIGHT_1982[8][0]
    wright = math.sqrt(w7**2 + (w8**2 - w7**2) * (lam**2 - 49) / (64 - 49)) / lam
    for theta_deg in (0.0, 9.70, 10.2, 10.8, 15.0):  # Table 4's collectives
        modes = natural_modes(model, p, math.radians(theta_deg))
        if theta_deg == 0.0:
            flap = min(m.frequency for m in modes if m.field == "flap")
            assert 0 < flap / wright - 1 < 1.5e-3
        # Torsion: w^2 = w0^2 + Omega^2 cos(2 theta) (k_m2^2 - k_m1^2) / k_m^2 with w0 = 8 and
        # 24 per rev (docs/theory.md sec. 6); the steady twist (under 0.3 deg) moves cos(2 theta)
        # by under 2e-3, the frequencies by under 3e-5.
        torsion = [m.frequency for m in modes if m.field == "torsion"]
        c2 = math.cos(2 * math.radians(theta_deg))
        assert torsion == pytest.approx([math.sqrt(64 + c2), math.sqrt(576 + c2)], rel=3e-5), theta_deg


# -- Fig. 2 (studies/fig02_frf.py) -----------------------------------------------------------
def test_fig2_frf_rigid_limit_and_direct_solution():
    # The study's accelerance (100 modes with the residual flexibility of the rest), port
    # vertical per hub vertical force. At 0 Hz the free airframe is a rigid body
    # (Newton-Euler). At the rotor harmonics the residual flexibility replaces each left-out
    # mode's 1/(w_k^2 - w^2) by 1/w_k^2, a relative error below (f / f_100)^2 of their share:
    # against the direct solution of (K - w^2 M) x = f, the error is below (f / f_100)^2.
    transfer = CabinTransfer(MODELS / "fuselage_truss.toml", [("port", "z")])
    model = transfer.model
    k, m = assemble(model)
    rigid = rigid_body_accelerance(model, m, [("port", "z")], [("hub", "z")])[0, 0]
    assert transfer.accelerance(np.array([0.0]))[0, 0, 2] == pytest.approx(rigid, rel=1e-10)
    f_top = transfer.modes.frequencies_hz[-1]
    freq = np.array([1, 2, 4]) * OMEGA / (2 * np.pi)
    modal = transfer.accelerance(2 * np.pi * freq)[:, 0, 2]
    direct = direct_frf(k, m, transfer.outputs, [model.dof("hub", "z")], 2 * np.pi * freq)[:, 0, 0]
    assert np.all(np.abs(modal - direct) < (freq / f_top) ** 2 * np.abs(direct))


# -- Figs 3-6 (studies/fig03_06_hub_harmonics.py) --------------------------------------------
@pytest.mark.parametrize("rotor", [
    "rotor4",
    pytest.param("rotor2", marks=pytest.mark.xfail(strict=True, reason=(
        "at Table 4's controls our 2-bladed rotor's 1/rev root vertical shear falls from 1324 N "
        "at mu = 0.10 to 747 N at mu = 0.15; the paper's Fig. 3 grows with mu"))),
])
def test_figs3_4_one_per_rev_vertical_shear_dominates_and_grows_with_mu(rotor):
    # The paper (Figs 3-4): one blade's root vertical shear has "a 1/rev dominant component,
    # as well as a magnitude that is proportional to the forward flight velocity".
    ones = []
    for mu in MUS:
        sz = np.abs(periodic(_name(rotor, mu)).blades[0].root_harmonics(8)["S_z"])
        assert np.argmax(sz[1:]) == 0, mu  # 1/rev the largest harmonic
        ones.append(sz[1])
    assert ones[0] < ones[1] < ones[2]


def test_figs5_6_asymmetric_blade_brings_one_per_rev_thrust():
    ratios = []
    for mu in (0.05, 0.15):
        sym = periodic(_name("rotor4", mu)).hub_harmonics()["T"]
        # A symmetric 4-bladed rotor passes only the 4p/rev harmonics (the paper, Fig. 5 text;
        # Johnson, Helicopter Theory, 1980, sec. 12.1).
        assert all(abs(sym[n]) < 1e-10 * sym[0].real for n in range(len(sym)) if n % 4), mu
        asym = periodic(_name("rotor4", mu, "asym_"))
        t = asym.hub_harmonics()["T"]
        # Eq. (2) with blades 2-4 alike: T_1 = sum_m S_z,1 e^{i 2 pi m / 4} = S_z,1 of blade 1
        # minus that of the others, exactly.
        sz1 = [b.root_harmonics(1)["S_z"][1] for b in asym.blades]
        assert sz1[1] == sz1[2] == sz1[3]
        assert t[1] == pytest.approx(sz1[0] - sz1[1], rel=1e-9)
        ratios.append(abs(t[1]) / abs(t[4]))
    # The paper: at mu = 0.15 "the ratio between the 1/rev harmonic and the (fundamental)
    # 4/rev one is much smaller than that in the mu = 0.05 case".
    assert ratios[1] < ratios[0] / 3


# -- Table 4 (studies/table04_trim.py) -------------------------------------------------------
def test_table4_trim_controls():
    # The shipped trim (Table 4's collective held, zero hub moments) gives the lateral cyclic
    # within 0.08 deg of the paper's at every mu and both rotors: the tolerance is the
    # documented model-against-paper difference (docs/theory.md sec. 11), not a fit.
    for rotor in ("rotor2", "rotor4"):
        long = []
        for mu in MUS:
            res = trimmed(_name(rotor, mu))
            theta0, theta1c, theta1s = (math.degrees(v) for v in (res.controls.theta0, res.controls.theta1c,
                                                                   res.controls.theta1s))
            paper = TABLE4[(rotor, mu)]
            assert theta0 == pytest.approx(paper[0], abs=1e-9)  # an input check: the trim holds Table 4's collective
            assert theta1c == pytest.approx(paper[1], abs=0.08), (rotor, mu)
            long.append(theta1s)
        # The paper's longitudinal cyclic is nose down and grows with mu.
        assert 0 > long[0] > long[1] > long[2], rotor


# -- Figs 7-10 (studies/fig07_10_argand.py) --------------------------------------------------
LOADS = ("T", "H", "Y", "Mx", "My", "Q")


def _segments(res, n):
    """Cabin acceleration (port, starboard) of each blade-root load harmonic at n/rev, as the study draws."""
    parts = {}
    for load, per in res.hub_contributions().items():
        for c in per[n]:
            parts.setdefault((c["component"], c["n"]), dict.fromkeys(LOADS, 0j))[load] += c["value"]
    h = cabin().accelerance(n * OMEGA)[0]
    return {key: h @ hub_load_vector(loads) for key, loads in parts.items()}


@pytest.mark.parametrize("name, n", [("rotor4_mu005", 4), ("rotor4_mu015", 4),
                                     ("rotor4_asym_mu005", 1), ("rotor4_asym_mu015", 1)])
def test_figs7_10_argand_segments(name, n):
    # The segments are the root-load harmonics that the rotating-to-fixed frame transfer
    # lets through to n/rev (Johnson, Helicopter Theory, 1980, sec. 12.1): the vertical
    # shear and lag moment at n/rev, the in-plane shears and the flap and torsion moments at
    # n -+ 1. For the 4/rev of the symmetric rotor these include the paper's list (Figs 7-8:
    # "the 3/rev and 5/rev root lag shear, the 4/rev root flap shear, and the 3/rev and
    # 5/rev root flap moment"); drawn head to tail they end at the total acceleration.
    res = periodic(name)
    segs = _segments(res, n)
    passed = {("S_z", n), ("N_L", n)} | {(c, k) for c in ("S_r", "S_x", "N_F", "N_T") for k in (n - 1, n + 1)}
    assert set(segs) <= passed
    if n == 4:
        assert {("S_x", 3), ("S_x", 5), ("S_z", 4), ("N_F", 3), ("N_F", 5)} <= set(segs)
    total = cabin().acceleration(n * OMEGA, hub_load_vector(res.hub_harmonics(), n))
    assert sum(segs.values()) == pytest.approx(total, rel=1e-10, abs=1e-12)


# -- Tables 5-6 (studies/table05_06_cabin.py) ------------------------------------------------
@pytest.mark.parametrize("truss", ["fuselage_truss_placed.toml", "fuselage_truss.toml"])
def test_tables5_6_cabin_levels(truss):
    # The default airframe (placed by frequency) and the first truss alike.
    acc = {}
    for mu in (0.05, 0.15):
        for kind in ("", "asym_"):
            hub = periodic(_name("rotor4", mu, kind)).hub_harmonics()
            for n in (1, 4):
                acc[(mu, kind, n)] = np.abs(cabin(truss).acceleration(n * OMEGA, hub_load_vector(hub, n))) / G0
    for mu in (0.05, 0.15):
        # Identical blades: no 1/rev ("would be null due to the blade balancing effect").
        assert np.all(acc[(mu, "", 1)] < 1e-10 * acc[(mu, "asym_", 1)])
        # The 4/rev is "not appreciably altered by the asymmetry": it is the blades' average,
        # one blade of four changing by 2.5 % moves it by about 0.6 % (a quarter of 2.5 %, measured
        # 0.47-0.62 %); the bound asserted is the asymmetry itself, 2.5 %.
        assert acc[(mu, "asym_", 4)] == pytest.approx(acc[(mu, "", 4)], rel=0.025)
    # Table 5 (mu = 0.05): the asymmetry's 1/rev exceeds the 4/rev at both points (0.0148,
    # 0.0152 against 0.0009 g), and Table 6: the 4/rev grows with mu (0.0009 to 0.0321 g).
    assert np.all(acc[(0.05, "asym_", 1)] > acc[(0.05, "asym_", 4)])
    assert np.all(acc[(0.15, "asym_", 4)] > acc[(0.05, "asym_", 4)])


# -- root-load methods (studies/root_load_methods.py) ----------------------------------------
def test_root_loads_close_the_rotor_energy_balance():
    # Energy conservation (conftest.power_balance): without profile drag and apparent mass,
    # the shaft and pitch-link power equals Omega R (lambda T - mu H) exactly; with them,
    # the excess is the profile power sigma c_d0 / 8 (1 + 3 mu^2) rho A (Omega R)^3 of
    # blade-element theory for an in-plane drag (Leishman, Principles of Helicopter
    # Aerodynamics, 2006, ch. 5; Johnson, Helicopter Theory, 1980, ch. 5), which neglects the
    # normal velocity in |V| (about 3 lambda^2 = 0.5 %) and the apparent-mass work: 1 %.
    # Force summation meets both; the modal (curvature) method, which the paper used, does not.
    # The exact balance needs the exact kinematics: the paper's ordering truncates the
    # airloads at second order and misses it by 4e-5 (``exact`` below; the shipped ordered
    # case meets the profile-power balance within its 1 %).
    case = load_case(CASES / "rotor4_mu015.toml")
    disc = replace(case.rotor.discretisation, ordering="full")
    exact = replace(case, rotor=replace(case.rotor, discretisation=disc))
    power_in, to_air = power_balance(solve_periodic(lossless(exact)))
    assert power_in == pytest.approx(to_air, rel=1e-6)
    res = periodic("rotor4_mu015")
    rotor = case.rotor
    profile = (rotor.solidity * rotor.base_blade.cd0 / 8 * (1 + 3 * case.mu**2) * rotor.air_density
               * math.pi * rotor.radius**2 * (rotor.omega * rotor.radius) ** 3)
    power_in, to_air = power_balance(res)
    assert power_in - to_air == pytest.approx(profile, rel=0.01)
    modal_in, _ = power_balance(res, "modal")
    assert abs(modal_in - to_air - profile) > 0.1 * profile


# -- Fig. 11 and Figs 12-15 (studies/fig11_gust_tip.py, fig12_15_gust_spectra.py) ------------
START = 99.0  # s on the gust clock: the paper's gust comes 100 s after the sudden start


@lru_cache(maxsize=None)
def gust_march(direction, method="implicit"):
    """The trimmed 4-bladed rotor at mu = 0.15 marched from its periodic state at 99 s
    through the gust and 2 s beyond, output every 2 deg (Newmark at 2 deg steps, or the
    default Radau route of the studies)."""
    trim = trimmed("rotor4_mu015")
    case = load_case(CASES / f"rotor4_gust_{direction}_mu015.toml").replace_controls(trim.controls)
    duration = case.gust.onset - START + case.gust.duration(case.flight_speed) + 2.0
    res = march(case, duration * case.rotor.omega / (2 * np.pi), 2.0, start=periodic_start(trim.response),
                inflow=trim.inflow, gust_time_offset=START, method=method)
    assert res.stopped is None
    return case, res


def _steady_gust(case, trim, vg):
    """The periodic response with a steady vertical gust vg (m/s) added to the air (fixed inflow)."""
    a, tip_speed = case.shaft_angle, case.rotor.omega * case.rotor.radius
    steady = replace(case, gust=None, mu=case.mu + math.sin(a) * vg / tip_speed, inflow_model="fixed",
                     fixed_inflow=trim.inflow - math.cos(a) * vg / tip_speed)
    return solve_periodic(steady)


def _at_gust_peak(case, res, values):
    """Mean of ``values`` over the revolution centred on the gust's peak."""
    t = res.t + START
    peak = case.gust.onset + case.gust.duration(case.flight_speed) / 2
    rev = 2 * np.pi / case.rotor.omega
    return float(np.mean(values[(t > peak - rev / 2) & (t <= peak + rev / 2)]))


def test_fig11_gust_raises_the_tip_flap_quasi_statically():
    case, res = gust_march("vertical")
    trim = trimmed("rotor4_mu015")
    flap = slice(0, case.rotor.discretisation.flap_modes)
    tip = res.q[:, 0, flap].sum(axis=1)
    # Before the gust the march follows the periodic orbit of the time-spectral solution
    # (an independent solver): the tip's range to 1 % of its swing (Newmark at 2 deg: period
    # error (w h)^2 / 12 = 2e-3 at 4/rev, extremes sampled to 1.5e-4).
    orbit = interpolate(trim.response.blades[0].q, np.linspace(0, 2 * np.pi, 721))[0][:, flap].sum(axis=1)
    before = tip[res.t + START < case.gust.onset]
    swing = np.ptp(orbit)
    assert before.min() == pytest.approx(orbit.min(), abs=0.01 * swing)
    assert before.max() == pytest.approx(orbit.max(), abs=0.01 * swing)
    # The gust takes 3.75 s, 50 times the flap mode's period: at its peak (2 V_g) the blade
    # is where the periodic solution with that steady gust puts it, to (w_gust / w_flap)^2
    # = 1e-3 of the rise plus the gust's curvature over the averaging revolution (0.3 %): 1 %.
    steady = _steady_gust(case, trim, 2 * case.gust.amplitude).blades[0].q[:, flap].sum(axis=1)
    rise = steady.mean() - orbit.mean()
    assert rise > 0  # an up-gust raises the coning
    assert _at_gust_peak(case, res, tip) - orbit.mean() == pytest.approx(rise, rel=0.01)


def test_fig11_to_15_radau_route_reproduces_the_newmark_march():
    # The studies march on the Radau route (24 deg steps, fifth order); Newmark at 2 deg is
    # the independent scheme. Newmark's own error dominates the difference: its period
    # error (w h)^2 / 12 = 2e-3 at 4/rev shifts the tip's phase by up to 2e-3 rad per
    # cycle of the ~0.012 R swing, ~1e-5 R or 1e-3 of it; the gust's slow rise is exact in both.
    for direction in ("vertical", "horizontal"):
        case, newmark = gust_march(direction)
        _, radau = gust_march(direction, "radau")
        assert radau.stopped is None and len(radau.t) == len(newmark.t)
        flap = slice(0, case.rotor.discretisation.flap_modes)
        tip_n, tip_r = (r.q[:, 0, flap].sum(axis=1) for r in (newmark, radau))
        assert np.max(np.abs(tip_r - tip_n)) < 2e-3 * np.ptp(tip_n)
        # The spectra to plotting accuracy: every line above 1 % of the largest within
        # 5 % (0.02 decades), the 4/rev line within 1 %.
        freq, acc_n = _spectrum(case, newmark)
        _, acc_r = _spectrum(case, radau)
        big = acc_n > 0.01 * acc_n.max()
        assert np.max(np.abs(np.log(acc_r[big] / acc_n[big]))) < 0.05
        four = np.argmin(np.abs(freq - 4 * OMEGA / (2 * np.pi)))
        assert acc_r[four] == pytest.approx(acc_n[four], rel=0.01)


def _spectrum(case, res):
    """Port vertical acceleration amplitude spectrum 0-60 Hz (as studies/fig12_15_gust_spectra.py)."""
    loads = hub_load_vector(res.hub, slice(0, -1)).T
    loads = loads - loads.mean(axis=0)
    spec = np.fft.rfft(loads, axis=0) * 2 / len(loads)
    freq = np.fft.rfftfreq(len(loads), res.t[1] - res.t[0])
    keep = (freq > 0) & (freq <= 60.0)
    h = cabin().accelerance(2 * np.pi * freq[keep])[:, 0, :]
    return freq[keep], np.abs(np.einsum("fi,fi->f", h, spec[keep]))


def test_figs12_15_gusts_bring_low_frequency_vibration():
    low = {}
    for direction in ("vertical", "horizontal"):
        case, res = gust_march(direction)
        freq, acc = _spectrum(case, res)
        low[direction] = acc[freq < 20].max()
        four = acc[np.argmin(np.abs(freq - 4 * OMEGA / (2 * np.pi)))]
        if direction == "vertical":
            # The paper (Figs 12-13): the gust "induces significant low-frequency vibrations of
            # the structure (even greater than that at the fundamental harmonic)".
            assert low[direction] > four
            # The slow thrust change behind it is quasi-static: at the gust's peak the thrust
            # of the periodic solution with that steady gust, 1 % of the change (as in Fig. 11).
            trim = trimmed("rotor4_mu015")
            steady = _steady_gust(case, trim, 2 * case.gust.amplitude).hub_harmonics()["T"][0].real
            before = trim.response.hub_harmonics()["T"][0].real
            assert _at_gust_peak(case, res, res.hub["T"]) - before == pytest.approx(steady - before, rel=0.01)
    # Figs 14-15: the horizontal gust, ten times stronger, shakes the cabin less than the
    # vertical one ("the vertical acceleration caused by this type of gust is weaker").
    assert low["horizontal"] < low["vertical"]
