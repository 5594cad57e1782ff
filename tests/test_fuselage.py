"""Fuselage finite elements: beam closed forms, FRF identities, the shipped model, Nastran."""

import json
import tomllib

import numpy as np
import pytest

from symrotor.errors import InputError
from symrotor.fe.assembly import assemble, reduce_to_active
from symrotor.fe.beam import Section, element_matrices
from symrotor.fe.frf import direct_frf, modal_frf, residual_flexibility
from symrotor.fe.modal import natural_modes, rigid_body_shapes
from symrotor.fe.model import load_fuselage, parse_fuselage
from symrotor.shapes import clamped_free_root

from conftest import rigid_body_accelerance

E, G, RHO, D, T = 70e9, 26.9e9, 2700.0, 0.05, 0.003
REV = 44.4 / (2 * np.pi)


def _beam_raw(n_el, length=2.0, axis=(1.0, 0.0, 0.0), timoshenko=False, d=D):
    ax = np.array(axis) / np.linalg.norm(axis)
    nodes = [{"name": f"n{i}", "xyz": list(ax * length * i / n_el)} for i in range(n_el + 1)]
    elems = [{"nodes": [f"n{i}", f"n{i + 1}"], "section": "tube"} for i in range(n_el)]
    pts = {p: f"n{n_el}" for p in ("hub", "port", "starboard", "engine", "tail_gearbox", "end_plate")}
    return {"materials": {"al": {"E": E, "G": G, "density": RHO}},
            "sections": {"tube": {"material": "al", "outer_diameter": d, "wall": T, "timoshenko": timoshenko}},
            "nodes": nodes, "elements": elems, "points": pts}


def _cantilever_frequencies(raw, count):
    raw = dict(raw, supports=[{"node": "n0"}])  # clamp node 0 (all six DOFs)
    model = parse_fuselage(raw, "beam")
    assert not model.free and len(model.active_dofs()) == model.n_dof - 6
    k, m, _ = reduce_to_active(model, *assemble(model))
    modes = natural_modes(k, m, model.xyz[1:], count, free=False)
    return modes.omega, model


@pytest.mark.parametrize("axis", [(1, 0, 0), (0.3, -0.5, 0.8)])
def test_cantilever_bending_axial_torsion(axis):
    # Euler-Bernoulli cantilever: w_n = (beta_n L)^2 sqrt(EI / (rho A L^4)) (Blevins, Table
    # 8-1); axial and torsion rods: w_n = (2n - 1) pi / (2L) sqrt(E/rho) and sqrt(G J/(rho Ip)).
    length = 2.0
    omega, model = _cantilever_frequencies(_beam_raw(40, length, axis), 14)
    s = model.sections["tube"]
    bend = [clamped_free_root(n) ** 2 * np.sqrt(s.e * s.iy / (s.density * s.area * length**4)) for n in (1, 2, 3)]
    axial = np.pi / (2 * length) * np.sqrt(s.e / s.density)
    tors = np.pi / (2 * length) * np.sqrt(s.g * s.j / (s.density * (s.iy + s.iz)))
    # Symmetric tube: each bending frequency comes twice (two planes).
    for b in bend:
        assert np.sum(np.abs(omega / b - 1) < 1e-3) == 2
    assert np.min(np.abs(omega / axial - 1)) < 1e-3
    assert np.min(np.abs(omega / tors - 1)) < 1e-3


@pytest.mark.parametrize("timoshenko", [False, True])
def test_tip_load_deflection_is_exact(timoshenko):
    # One element under a tip force P: w = P L^3 / (3 EI), plus P L / (kappa G A) with
    # shear deformation (Timoshenko & Gere, Mechanics of Materials; the element with the
    # shear parameter is exact for end loads, Przemieniecki 1968, sec. 5.6).
    sec = Section.tube(0.12, 0.01, E, G, RHO, timoshenko)
    length = 0.3
    k, _ = element_matrices(sec, [0, 0, 0], [length, 0, 0], [0, 0, 1])
    free = np.arange(6, 12)
    load = np.zeros(6)
    load[2] = 1000.0
    w = np.linalg.solve(k[np.ix_(free, free)], load)[2]
    expected = 1000.0 * length**3 / (3 * E * sec.iy)
    if timoshenko:
        expected += 1000.0 * length / (0.5 * G * sec.area)
    assert w == pytest.approx(expected, rel=1e-12)


def test_timoshenko_tends_to_euler_bernoulli_for_a_slender_beam():
    # Shear deformation lowers the frequency by a share that falls like (r_gyration / L)^2.
    gaps = []
    for length in (2.0, 4.0):
        eb = _cantilever_frequencies(_beam_raw(20, length), 2)[0][0]
        ti = _cantilever_frequencies(_beam_raw(20, length, timoshenko=True), 2)[0][0]
        assert ti < eb
        gaps.append(1 - ti / eb)
    assert gaps[0] / gaps[1] == pytest.approx(4.0, rel=0.05)


def test_element_matrices_symmetric_rigid_modes_free():
    sec = Section.tube(D, T, E, G, RHO)
    k, m = element_matrices(sec, [0, 0, 0], [0.4, 0.3, 0.2], [0, 0, 1])
    assert np.allclose(k, k.T) and np.allclose(m, m.T)
    r = rigid_body_shapes(np.array([[0, 0, 0], [0.4, 0.3, 0.2]]))
    assert np.allclose(k @ r, 0, atol=1e-6 * np.abs(k).max())
    # The translational mass of the element is rho A L in every direction.
    assert np.allclose((r[:, :3].T @ m @ r[:, :3]), sec.density * sec.area * np.sqrt(0.29) * np.eye(3))


@pytest.fixture(scope="module")
def truss(models_dir):
    model = load_fuselage(models_dir / "fuselage_truss.toml")
    k, m = assemble(model)
    return model, k, m, natural_modes(k, m, model.xyz, 100)


TABLE1_KG = {"structure": 420.0, "engine": 180.0, "tail_gearbox": 40.0, "end_plate": 2.0}
"""The paper's Table 1 (fuselage masses, kg)."""


def _rigid_masses(model):
    """Rigid-body mass of the assembled mass matrix in x, y and z, kg."""
    r = rigid_body_shapes(model.xyz)[:, :3]
    return np.diag(r.T @ (assemble(model)[1] @ r))


def test_shipped_truss_masses_are_table1(truss):
    # Paper Table 1 (structure 420, engine 180, tail gearbox 40, end plate 2 kg) plus its
    # 180 kg payload and the four blades (Table 2: 5.9 kg/m over 4.5 m) at the hub, weighed
    # in the assembled mass matrix: all of it, then the beams alone (the consistent element
    # masses), and with each group taken away.
    from dataclasses import replace

    model = truss[0]
    full = dict(TABLE1_KG, payload=180.0, rotor=4 * 5.9 * 4.5)
    assert _rigid_masses(model) == pytest.approx([sum(full.values())] * 3, rel=1e-12)
    assert _rigid_masses(replace(model, masses=[])) == pytest.approx([TABLE1_KG["structure"]] * 3, rel=1e-12)
    for group, kg in full.items():
        if group != "structure":
            rest = replace(model, masses=[lm for lm in model.masses if lm.group != group])
            assert _rigid_masses(rest) == pytest.approx([sum(full.values()) - kg] * 3, rel=1e-12), group


def test_shipped_truss_modal_density(truss):
    model, _, _, modes = truss
    f = modes.frequencies_hz
    assert model.n_nodes >= 60 and modes.n_rigid == 6 and np.all(f[:6] == 0) and f[6] > 1.0
    elastic = f[6:]
    assert np.sum(elastic < 60) >= 20
    for n in (1, 2, 4):
        assert np.min(np.abs(elastic / (n * REV) - 1)) > 0.03, f"mode within 3 % of {n}/rev"
    assert set(model.points) >= {"hub", "port", "starboard", "engine", "tail_gearbox", "end_plate"}


def test_frf_reciprocity_and_modal_equals_direct(truss):
    model, k, m, modes = truss
    a, b = model.dof("port", "z"), model.dof("hub", "x")
    omega = 2 * np.pi * np.array([3.3, 17.0, 41.7, 55.5])
    direct_ab = direct_frf(k, m, [a], [b], omega)[:, 0, 0]
    direct_ba = direct_frf(k, m, [b], [a], omega)[:, 0, 0]
    assert direct_ab == pytest.approx(direct_ba, rel=1e-9)  # Maxwell-Betti: H_ij = H_ji
    all_modes = natural_modes(k, m, model.xyz, model.n_dof)
    assert modal_frf(all_modes, [a], [b], omega)[:, 0, 0] == pytest.approx(direct_ab, rel=1e-7)
    # 100 modes: the residual flexibility is the static part of the modes left out, so it
    # removes the truncation error as the frequency goes to zero and never adds to it.
    resid = residual_flexibility(k, m, modes, [a], [b])
    err_plain = np.abs(modal_frf(modes, [a], [b], omega)[:, 0, 0] - direct_ab)
    err_resid = np.abs(modal_frf(modes, [a], [b], omega, residual=resid)[:, 0, 0] - direct_ab)
    assert np.all(err_resid < err_plain)
    assert err_resid[0] < 0.01 * err_plain[0]


def test_static_limit_and_rigid_body_acceleration(truss):
    model, k, m, modes = truss
    # Static limit: the inertia-relief flexibility equals the sum over all elastic modes.
    all_modes = natural_modes(k, m, model.xyz, model.n_dof)
    none_kept = type(all_modes)(all_modes.omega[:6], all_modes.shapes[:, :6], 6)
    g = residual_flexibility(k, m, none_kept, [model.dof("port", "z")], [model.dof("hub", "z")])
    el = all_modes.shapes[:, 6:] / all_modes.omega[6:]
    assert g[0, 0] == pytest.approx(el[model.dof("port", "z")] @ el[model.dof("hub", "z")], rel=1e-8)
    # Low frequency: the free body accelerates as a rigid one (Newton-Euler, with the mass,
    # centre of mass and inertia taken from the assembled mass matrix).
    expected = rigid_body_accelerance(model, m, [("port", d) for d in "xyz"], [("hub", "z")])[:, 0]
    h = modal_frf(modes, [model.dof("port", d) for d in "xyz"], [model.dof("hub", "z")], np.array([2 * np.pi * 1e-4]))
    assert h[0, :, 0].real == pytest.approx(expected, rel=1e-6, abs=1e-10)
    # The centre of mass accelerates at F/m at every frequency (r_z^T K = 0).
    r = rigid_body_shapes(model.xyz)
    hz = direct_frf(k, m, list(range(model.n_dof)), [model.dof("hub", "z")], np.array([2 * np.pi * 23.0]))[0, :, 0]
    assert (r[:, 2] @ (m @ hz)).real == pytest.approx(1.0, rel=1e-9)


def _bad(models_dir, tmp_path, edit):
    raw = tomllib.load(open(models_dir / "fuselage_truss.toml", "rb"))
    edit(raw)
    return raw


@pytest.mark.parametrize("edit, field, words", [
    (lambda r: r["sections"]["frame"].update(colour=1), "sections.frame.colour", "unknown key"),
    (lambda r: r["truss"]["sections"].update(frame="nope"), "truss (element c0_fp-c0_fc).section", "unknown section"),
    (lambda r: r["truss"]["sections"].pop("mast"), "truss.sections.mast", "missing"),
    (lambda r: r.update(nodes=[{"name": "x1", "xyz": [9, 9, 9]}]), "nodes", "no element, so no stiffness"),
    (lambda r: r.update(nodes=[{"name": "x1", "xyz": [9, 9, 9]}, {"name": "x2", "xyz": [9, 9, 10]}],
                        elements=[{"nodes": ["x1", "x2"], "section": "frame"}]), "elements", "falls apart into 2 parts"),
    (lambda r: r.update(nodes=[{"name": "x1", "xyz": [-1.6, -0.65, 0.0]}],
                        elements=[{"nodes": ["c0_fp", "x1"], "section": "frame"}]), "elements[0].nodes", "zero-length"),
    (lambda r: r["masses"][0].update(node="tailplane"), "masses[0].node", "unknown node or point"),
    (lambda r: r["materials"]["aluminium"].update(E=-1.0), "materials.aluminium.E", "[1, 1e+18] Pa"),
    (lambda r: r.update(wings=1), "wings", "unknown table"),
    (lambda r: r.update(supports=[{"node": "hub", "dofs": ["z", "w"]}]), "supports[0].dofs", "list of x, y, z"),
])
def test_bad_fuselage_files(models_dir, tmp_path, edit, field, words):
    raw = _bad(models_dir, tmp_path, edit)
    with pytest.raises(InputError) as info:
        parse_fuselage(raw, "fus.toml")
    assert str(info.value).startswith(f"fus.toml: field '{field}': ")
    assert words in str(info.value)


def test_nastran_round_trip(truss, tmp_path):
    pytest.importorskip("pyNastran", reason="pyNastran is the optional extra symrotor[nastran]")
    from symrotor.fe.nastran import export_bdf, import_bdf

    model, k, m, modes = truss
    path = tmp_path / "truss.bdf"
    export_bdf(model, path)
    back = import_bdf(path)
    k2, m2 = assemble(back)
    assert abs(k - k2).max() <= 1e-9 * abs(k).max()
    assert abs(m - m2).max() <= 1e-12 * abs(m).max()
    assert back.points == model.points and back.node_names == model.node_names
    assert back.group_masses() == pytest.approx(model.group_masses(), rel=1e-12)
    text = path.read_text()
    for card in ("GRID*", "CBAR*", "PBAR*", "MAT1*", "CONM2*", "EIGRL", "SOL 103"):
        assert card in text


def test_fuselage_command(models_dir, tmp_path, cli):
    png = tmp_path / "frf.png"
    res = cli("fuselage", models_dir / "fuselage_truss.toml", "--modes", "26", "--frf", "port:z,hub:z", "--plot", png,
              "--json")
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    assert out["masses"]["total"] == pytest.approx(928.2)
    assert len(out["frequencies_hz"]) == 26 and out["rigid_body_modes"] == 6
    assert len(out["frf"]["magnitude"]) == len(out["frf"]["frequency_hz"])
    assert png.read_bytes()[:4] == b"\x89PNG"
    bad = cli("fuselage", models_dir / "fuselage_truss.toml", "--frf", "cockpit:z,hub:z")
    assert bad.returncode == 2 and "unknown point or node 'cockpit'" in bad.stderr and "Traceback" not in bad.stderr


def test_fuselage_command_with_supports(tmp_path, cli):
    # A clamped aluminium tube listed explicitly: the command finds no rigid-body modes and
    # the first bending frequency of Euler-Bernoulli, (1.8751)^2 sqrt(EI / (rho A L^4)).
    raw = _beam_raw(30, 2.0)
    lines = ['[materials.al]', f'E = {E}', f'G = {G}', f'density = {RHO}', '[sections.tube]',
             'material = "al"', f'outer_diameter = {D}', f'wall = {T}', '[points]']
    lines += [f'{k} = "{v}"' for k, v in raw["points"].items()]
    for n in raw["nodes"]:
        lines += ["[[nodes]]", f'name = "{n["name"]}"', f"xyz = {list(map(float, n['xyz']))}"]
    for e in raw["elements"]:
        lines += ["[[elements]]", f'nodes = {json.dumps(e["nodes"])}', 'section = "tube"']
    lines += ["[[supports]]", 'node = "n0"']
    path = tmp_path / "beam.toml"
    path.write_text("\n".join(lines) + "\n")
    res = cli("fuselage", path, "--modes", "8", "--frf", "end_plate:z,end_plate:z", "--json")
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    sec = Section.tube(D, T, E, G, RHO)
    first = clamped_free_root(1) ** 2 * np.sqrt(E * sec.iy / (RHO * sec.area * 2.0**4)) / (2 * np.pi)
    assert out["rigid_body_modes"] == 0
    assert out["frequencies_hz"][0] == pytest.approx(first, rel=1e-3)
    assert out["frf"]["residual_flexibility"] is False


def test_nastran_round_trip_keeps_supports_and_shear(tmp_path):
    # A clamped Timoshenko tube: SPC1 carries the clamp and PBAR K1 = K2 the shear factor, so
    # the imported model has the same supports, sections and matrices.
    pytest.importorskip("pyNastran", reason="pyNastran is the optional extra symrotor[nastran]")
    from symrotor.fe.nastran import export_bdf, import_bdf

    raw = dict(_beam_raw(6, timoshenko=True), supports=[{"node": "n0"}, {"node": "n6", "dofs": ["y", "rz"]}])
    model = parse_fuselage(raw, "beam")
    path = tmp_path / "beam.bdf"
    export_bdf(model, path)
    back = import_bdf(path)
    assert back.supports == model.supports and not back.free
    assert [s.shear_factor for s in back.sections.values()] == [0.5]
    k, m = assemble(model)
    k2, m2 = assemble(back)
    # 16-character fields keep about 11 digits of the small second moments of area.
    assert abs(k - k2).max() <= 1e-9 * abs(k).max()
    assert abs(m - m2).max() <= 1e-9 * abs(m).max()
    text = path.read_text()
    assert "SPC1" in text and "SPC = 1" in text
