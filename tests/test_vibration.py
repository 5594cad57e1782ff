"""Seat vibration from hub loads: the FRF route against direct solves, and the transient
route against an independent time-domain integration of the modal equations."""

import math

import numpy as np
import pytest
from scipy.linalg import expm

from symrotor.cabin import HUB_DOFS, hub_load_vector
from symrotor.comfort import weighting_factor
from symrotor.fe.assembly import assemble
from symrotor.fe.model import parse_fuselage
from symrotor.vibration import periodic_vibration, transfer_for, transient_vibration

E, G, RHO = 70e9, 26.9e9, 2700.0
LOADS = ("T", "H", "Y", "Mx", "My", "Q")


def _frame(n_el=8):
    """A free-free L-shaped tube frame: hub at one end, the cabin points along it."""
    nodes = [{"name": f"n{i}", "xyz": [0.5 * i, 0.0, 0.0]} for i in range(n_el + 1)]
    nodes.append({"name": "top", "xyz": [0.0, 0.0, 0.8]})
    elems = [{"nodes": [f"n{i}", f"n{i + 1}"], "section": "tube"} for i in range(n_el)]
    elems.append({"nodes": ["n0", "top"], "section": "tube"})
    pts = {"hub": "top", "port": f"n{n_el // 2}", "starboard": f"n{n_el}", "engine": "n1",
           "tail_gearbox": f"n{n_el - 1}", "end_plate": f"n{n_el}"}
    raw = {"materials": {"al": {"E": E, "G": G, "density": RHO}},
           "sections": {"tube": {"material": "al", "outer_diameter": 0.06, "wall": 0.003}},
           "nodes": nodes, "elements": elems, "points": pts,
           "masses": [{"node": "n2", "mass": 20.0, "group": "payload"}]}
    return parse_fuselage(raw, "frame")


def _direct_accelerance(model, outputs, omega, zeta, transfer):
    """(K + i w C - w^2 M)^-1 at one frequency, C the modal damping matrix of every elastic mode."""
    k, m = (a.toarray() for a in assemble(model))
    modes = transfer.modes
    phi, wr = modes.shapes[:, modes.n_rigid:], modes.omega[modes.n_rigid:]
    mphi = m @ phi
    c = mphi @ np.diag(2 * zeta * wr) @ mphi.T  # Phi^T C Phi = diag(2 zeta w_r)
    inputs = [model.dof("hub", d) for d in HUB_DOFS]
    x = np.linalg.solve(k + 1j * omega * c - omega**2 * m, np.eye(len(k))[:, inputs])
    return -(omega**2) * x[outputs]


@pytest.mark.parametrize("zeta", [0.0, 0.03])
def test_one_harmonic_through_the_frf_is_the_direct_solve(zeta):
    # Eq. (4) for a single harmonic: a_n = H_A(n Omega) F_n, with every mode kept the modal
    # accelerance equals (K + i w C - w^2 M)^-1 (-w^2) for modal damping C.
    model = _frame()
    points = ["port", "starboard"]
    transfer = transfer_for(model, points, n_modes=model.n_dof, zeta=zeta)
    omega, n = 44.4, 3
    hub = {k: np.zeros(5, dtype=complex) for k in LOADS}
    hub["T"][n], hub["My"][n], hub["Q"][n] = 100.0 - 20j, 35.0j, 12.0
    out = periodic_vibration(hub, omega, transfer, points, range(1, 5))
    outputs = [model.dof(p, d) for p in points for d in "xyz"]
    expected = _direct_accelerance(model, outputs, n * omega, zeta, transfer) @ hub_load_vector(hub, n)
    got = np.array([out[i].acceleration[d][n - 1] for i in range(2) for d in "xyz"])
    assert got == pytest.approx(expected, rel=1e-7, abs=1e-9 * np.max(np.abs(expected)))
    # The other harmonics carry no load, so no acceleration.
    assert all(abs(out[0].acceleration["z"][k]) < 1e-12 for k in (0, 1, 3))


def test_pure_tone_weighted_rms():
    # A single line of amplitude A at f has the weighted r.m.s. |W(f)| A / sqrt(2)
    # (ISO 2631-1, 6.1: the r.m.s. of a sinusoid is its amplitude over sqrt(2)).
    model = _frame()
    transfer = transfer_for(model, ["port"], n_modes=model.n_dof, zeta=0.02)
    hub = {k: np.zeros(3, dtype=complex) for k in LOADS}
    hub["T"][2] = 50.0
    pv = periodic_vibration(hub, 44.4, transfer, ["port"], range(1, 3))[0]
    f = 2 * 44.4 / (2 * math.pi)
    for d, kind in (("x", "d"), ("y", "d"), ("z", "k")):
        amp = abs(pv.acceleration[d][1])
        assert pv.weighted_rms[d] == pytest.approx(float(weighting_factor(kind, f)) * amp / math.sqrt(2), rel=1e-12)
    assert pv.total_value == pytest.approx(math.sqrt(sum(v**2 for v in pv.weighted_rms.values())), rel=1e-12)


def _modal_time_domain(transfer, t_fine, loads_fine, out_index):
    """Periodic response of every mode to a piecewise-linear load, integrated exactly.

    Each mode obeys x'' + 2 zeta w x' + w^2 x = phi_in^T f(t); over a step with f linear
    the augmented state [x, x', f, f'] evolves by one matrix exponential (no approximation
    but the linear interpolation of f). The periodic start solves x(T) = x(0). Rigid-body
    modes accelerate with phi_in^T f.
    """
    modes = transfer.modes
    dt = t_fine[1] - t_fine[0]
    forcing = modes.shapes[transfer.inputs].T @ loads_fine.T  # (modes, samples)
    acc = np.zeros((len(t_fine), len(out_index)))
    phi_out = modes.shapes[[transfer.outputs[i] for i in out_index]]
    for r in range(len(modes.omega)):
        f = forcing[r]
        if r < modes.n_rigid:
            acc += np.outer(f, phi_out[:, r])
            continue
        w, z = modes.omega[r], transfer.zeta
        a = np.array([[0, 1, 0, 0], [-w * w, -2 * z * w, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0]], dtype=float)
        step = expm(a * dt)
        slope = np.diff(f, append=f[0]) / dt  # periodic: the last segment returns to f[0]
        free, forced = step[:2, :2], step[:2, 2:]
        x = np.zeros((len(f), 2))
        for k in range(len(f) - 1):
            x[k + 1] = free @ x[k] + forced @ [f[k], slope[k]]
        end = free @ x[-1] + forced @ [f[-1], slope[-1]]  # state one period after the start
        periodic = np.linalg.solve(np.eye(2) - np.linalg.matrix_power(free, len(f)), end)
        hom = np.zeros_like(x)
        hom[0] = periodic
        for k in range(len(f) - 1):
            hom[k + 1] = free @ hom[k]
        x += hom
        xdd = f - 2 * z * w * x[:, 1] - w * w * x[:, 0]
        acc += np.outer(xdd, phi_out[:, r])
    return acc


def test_transient_route_agrees_with_the_time_domain_modal_model():
    # A gust-like record: a 1 - cos thrust pulse on a 4/rev load, over whole revolutions.
    # The Fourier route (the record as one period) and a time-domain integration of the
    # modal equations with the periodic start are independent; they must agree to the
    # latter's interpolation error, O((f dt)^2) for the fine step used.
    model = _frame()
    points = ["port"]
    transfer = transfer_for(model, points, n_modes=model.n_dof, zeta=0.05)
    omega, revs, per_rev = 44.4, 6, 180
    period = 2 * math.pi / omega
    t = np.arange(revs * per_rev) * period / per_rev

    def record(tt):
        pulse = np.where((tt > 0.1) & (tt < 0.5), 1 - np.cos(2 * np.pi * (tt - 0.1) / 0.4), 0.0)
        four = np.cos(4 * omega * tt + 0.3)
        return {"T": 400 * pulse + 20 * four, "H": 5 * four, "Y": 0 * tt, "Mx": 30 * pulse, "My": 15 * four,
                "Q": 10 * pulse}

    _, _, acc = transient_vibration(t, record(t), transfer, points)
    fine = 16
    t_fine = np.arange(revs * per_rev * fine) * period / (per_rev * fine)
    loads_fine = hub_load_vector(record(t_fine)).T
    loads_fine = loads_fine - loads_fine.mean(axis=0)
    td = _modal_time_domain(transfer, t_fine, loads_fine, [0, 1, 2])[::fine]
    scale = np.max(np.abs(td))
    assert scale > 1e-3
    # The Fourier route sees the record as band-limited at its sampling; the pulse's kinks
    # (in its second derivative) put a little content above that, which the fine time route
    # resolves: they differ by 2e-5 of the peak here. (With a 4 times finer record the
    # difference grew to 8e-5: what dominates is that band-limiting, not the time route's
    # O((f dt)^2) interpolation error, which the docstring bounds from above.)
    assert np.max(np.abs(acc[:, 0, :] - td)) < 1e-4 * scale
