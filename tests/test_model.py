"""Tests of fowtwin.model: the surrogate's model built from the OpenFAST base deck."""

import numpy as np
import pytest
from _surrogate_model import built_model, config_tmd_mass

from fowtwin.deck import base_deck_dir, default_stc_files, read_deck, read_stc_positions
from fowtwin.errors import DeckError
from fowtwin.model.build import build_model, model_hash
from fowtwin.model.mass import BALLAST_KEYS, ballast_without_tmds
from fowtwin.model.mooring import mooring_state, mooring_system
from fowtwin.model.radiation import era_fit, natural_periods, radiation_irf
from fowtwin.model.wamit import read_wamit_1, read_wamit_hst

#: OpenFAST v5.0.0 ElastoDyn summary (ED.sum) of the base deck: total mass [kg]
#: (reported in notes/surrogate-design.md §2, an independent implementation of the same sum).
ED_SUM_TOTAL_MASS = 20_252_259.297


@pytest.fixture(scope="module")
def ds():
    return built_model()


@pytest.fixture(scope="module")
def deck():
    return read_deck()


def test_total_mass_equals_elastodyn_sum(ds):
    assert float(ds.total_mass) == pytest.approx(ED_SUM_TOTAL_MASS, abs=0.5)
    parts = sum(
        float(ds[f"part_mass_{p}"])
        for p in ("platform", "tower", "yaw_bearing", "nacelle", "hub", "blades")
    )
    assert parts == pytest.approx(float(ds.total_mass), rel=1e-12)


def test_tower_mass_matches_trapezoid_integral(deck, ds):
    ed, tw = deck["elastodyn"], deck["tower"]
    length = ed["TowerHt"] - ed["TowerBsHt"]
    integral = (
        np.trapezoid(np.asarray(tw["TMassDen"]), np.asarray(tw["HtFract"])) * length
    )
    assert float(ds.part_mass_tower) == pytest.approx(integral, rel=2e-3)


def test_mass_matrix_is_symmetric_positive_definite(ds):
    m = ds.mass_matrix.values
    np.testing.assert_allclose(m, m.T)
    assert np.all(np.linalg.eigvalsh(m) > 0)
    # surge-pitch coupling = sum(m z), heave-pitch = -sum(m x)
    assert m[0, 2] == pytest.approx(float(ds.first_moment_z))
    assert m[1, 2] == pytest.approx(-float(ds.first_moment_x))


def test_option_a_platform_plus_tmds_is_the_deck_platform(deck, ds):
    ed = deck["elastodyn"]
    m_t, z_t, x_t = ds.tmd_mass.values, ds.tmd_z.values, ds.tmd_x.values
    m_p = float(ds.optionA_PtfmMass)
    z_p = float(ds.optionA_PtfmCMzt)
    assert m_p + m_t.sum() == pytest.approx(ed["PtfmMass"])
    assert (m_p * z_p + (m_t * z_t).sum()) / ed["PtfmMass"] == pytest.approx(
        ed["PtfmCMzt"]
    )
    # pitch inertia about the PRP is conserved
    i_new = float(ds.optionA_PtfmPIner) + m_p * z_p**2 + (m_t * (x_t**2 + z_t**2)).sum()
    i_old = ed["PtfmPIner"] + ed["PtfmMass"] * ed["PtfmCMzt"] ** 2
    assert i_new == pytest.approx(i_old, rel=1e-9)


def test_option_a_values_are_the_shared_ballast_booking(deck, ds):
    """model.nc's optionA_* are exactly fowtwin.model.mass.ballast_without_tmds of the deck."""
    ed = deck["elastodyn"]
    pos = np.stack([ds.tmd_x.values, ds.tmd_y.values, ds.tmd_z.values], axis=1)
    booking = ballast_without_tmds(
        ed["PtfmMass"],
        (ed["PtfmCMxt"], ed["PtfmCMyt"], ed["PtfmCMzt"]),
        (ed["PtfmRIner"], ed["PtfmPIner"], ed["PtfmYIner"]),
        tmd_mass=float(ds.tmd_mass[0]),
        positions=pos,
    )
    for key in BALLAST_KEYS:
        assert float(ds[f"optionA_{key}"]) == pytest.approx(
            booking[key], rel=1e-12, abs=1e-9
        )


def test_model_tmd_mass_comes_from_the_caller(ds):
    assert np.all(ds.tmd_mass.values == config_tmd_mass())
    with pytest.raises(TypeError, match="tmd_mass"):
        build_model()


def test_tmds_heavier_than_the_platform_are_refused():
    with pytest.raises(DeckError, match="reduce tmd.mass"):
        build_model(tmd_mass=1.0e7, mooring_dynamics="none")


def test_static_equilibrium_balances_vertical_forces(ds):
    q0 = ds.equilibrium.values
    c = ds.hydrostatic_stiffness.values
    net = float(ds.buoyancy) - float(ds.weight) + float(ds.mooring_vertical_force)
    net -= c[1] @ q0
    assert abs(net) < 1e-6 * float(ds.weight)
    # the RNA sits upwind, so the platform pitches nose-up (negative) at rest
    assert q0[2] < 0


def test_mooring_stiffness_matches_finite_differences(deck, ds):
    ms = mooring_system(deck["moordyn_file"], float(ds.water_depth))
    q0 = ds.equilibrium.values
    k = ds.mooring_stiffness.values
    for j in range(3):
        h = 0.05 if j < 2 else 1e-3
        dq = np.zeros(3)
        dq[j] = h
        fp = mooring_state(ms, q0 + dq)[0]
        fn = mooring_state(ms, q0 - dq)[0]
        col = -(fp - fn) / (2 * h)
        np.testing.assert_allclose(k[j, j], col[j], rtol=1e-2)


def test_radiation_fit_tracks_wamit(ds):
    err = ds.radiation_fit_error.values
    assert np.all(np.diag(err) < 0.06)
    assert err[0, 2] < 0.06
    assert np.max(np.linalg.eigvals(ds.radiation_A.values).real) < 0


def test_irf_reproduces_wamit_added_mass(ds):
    """Ogilvie: A(w) = A_inf - (1/w) int K(t) sin(w t) dt (independent of the ERA fit)."""
    w = ds.wamit_omega.values
    b = ds.radiation_damping.values
    t = np.arange(0.0, 120.0, 0.05)
    k = radiation_irf(w, b[:, 1:2, 1:2], t)[:, 0, 0]
    for wi in (0.3, 0.5, 0.8, 1.2):
        a = float(ds.added_mass_inf[1, 1]) - np.trapezoid(k * np.sin(wi * t), t) / wi
        ref = np.interp(wi, w, ds.added_mass.values[:, 1, 1])
        assert a == pytest.approx(ref, rel=0.01)


def test_locked_natural_periods_in_acceptance_band(ds):
    periods = dict(zip(ds.dof.values, ds.natural_period_locked.values, strict=True))
    assert 20.4 <= periods["heave"] <= 20.8
    assert 28.0 <= periods["pitch"] <= 28.8
    assert periods["surge"] > 100


def test_natural_periods_undamped_oscillator():
    m = np.diag([2.0, 3.0])
    k = np.diag([8.0, 27.0])
    w = np.array([0.1, 10.0])
    periods = natural_periods(m, k, w, np.zeros((2, 2, 2)))
    np.testing.assert_allclose(periods, [2 * np.pi / 2.0, 2 * np.pi / 3.0])


def test_era_recovers_a_known_system():
    a = np.array([[-0.1, 1.0], [-1.0, -0.1]])
    b = np.array([[0.0], [1.0]])
    c = np.array([[1.0, 0.0]])
    dt = 0.1
    t = np.arange(200) * dt
    from scipy.linalg import expm

    markov = np.stack([c @ expm(a * ti) @ b for ti in t])
    a2, b2, c2 = era_fit(markov, dt, 2)
    np.testing.assert_allclose(
        np.sort_complex(np.linalg.eigvals(a2)),
        np.sort_complex(np.linalg.eigvals(a)),
        atol=1e-8,
    )
    np.testing.assert_allclose(
        c2 @ expm(a2 * 1.3) @ b2, c @ expm(a * 1.3) @ b, atol=1e-8
    )


def test_wamit_hst_scaling(tmp_path):
    f = tmp_path / "x.hst"
    f.write_text("3 3 2.0\n3 5 0.5\n5 5 4.0\n")
    c = read_wamit_hst(f, rho=1000.0, g=10.0, ulen=2.0)
    assert c[2, 2] == pytest.approx(2.0 * 1e4 * 2.0**2)
    assert c[2, 4] == pytest.approx(0.5 * 1e4 * 2.0**3)
    assert c[4, 4] == pytest.approx(4.0 * 1e4 * 2.0**4)


def test_wamit_1_special_periods_and_scaling(tmp_path):
    f = tmp_path / "x.1"
    f.write_text("-1 3 3 5.0\n0 3 3 4.0\n6.283185307 3 3 3.0 2.0\n")
    r = read_wamit_1(f, rho=1000.0)
    assert r["A0"][2, 2] == 5000.0 and r["Ainf"][2, 2] == 4000.0
    assert r["omega"][0] == pytest.approx(1.0)
    assert r["B"][0, 2, 2] == pytest.approx(2000.0)


def test_stc_positions_of_the_deck():
    files = default_stc_files(base_deck_dir())
    pos = read_stc_positions(files)
    np.testing.assert_array_equal(read_stc_positions(), pos)
    assert pos.shape == (3, 3)
    assert pos[:, 0].sum() == pytest.approx(0.0, abs=1e-3)
    assert pos[1, 1] == pytest.approx(-pos[2, 1])


def test_missing_stc_file_is_a_clear_error(tmp_path):
    with pytest.raises(DeckError, match="does not exist"):
        read_stc_positions([tmp_path / "nope.dat"])


def test_model_hash_is_stable(ds):
    assert model_hash(ds) == ds.attrs["model_hash"]


#: OpenFAST v5.0.0 free-decay periods of the base deck with full MoorDyn, TMDs absent (=
#: locked, option A) [s] (notes/surrogate-design.md §5, an independent simulation).
OPENFAST_MOORDYN_PERIODS = {"heave": 20.63, "pitch": 28.51}


def _rigid_tower_periods(ds, *, lines=True):
    """Locked natural periods of a model with its tower correction taken out (rigid)."""
    mass = ds.mass_matrix.values + (ds.mooring_added_mass.values if lines else 0.0)
    return natural_periods(
        mass,
        ds.restoring_stiffness.values,
        ds.wamit_omega.values,
        ds.added_mass.values,
    )


def test_moordyn_line_dynamics_reproduce_openfast_periods(ds):
    # the reference was a rigid-tower OpenFAST run: compare the rigid-tower periods
    assert ds.attrs["build_mooring_dynamics"] == "moordyn"
    rigid = dict(
        zip(("surge", "heave", "pitch"), _rigid_tower_periods(ds), strict=True)
    )
    for dof, ref in OPENFAST_MOORDYN_PERIODS.items():
        got = rigid[dof]
        assert got == pytest.approx(ref, rel=0.005), dof
        assert float(ds.natural_period_locked.sel(dof=dof)) >= got * (1 - 1e-5), dof
    m_add, b_add = ds.mooring_added_mass.values, ds.mooring_damping.values
    assert np.all(np.diag(m_add) > 0) and np.all(np.diag(b_add) > 0)
    assert np.all(ds.mooring_fit_residual.values < 0.25)


#: The first tower fore-aft mode of the deck from an independent implementation (the
#: surrogate-design note §7: ElastoDyn mode shape, 20 tower elements, RNA point masses).
NOTE_TOWER_MODE = {
    "m_qq": 1.253e6,  # modal mass [kg]
    "k_elastic": 6.18e6,  # int EI phi''^2 [N m-1]
    "S_q": 1.595e8,  # tower-base moment per tower-top acceleration [kg m]
    "G_q": 1.237e7,  # tower-base gravity moment per tower-top deflection [N]
}


def test_tower_mode_terms_match_the_independent_derivation(deck):
    from fowtwin.model.mass import mass_properties, tower_fore_aft_mode

    props = mass_properties(deck["elastodyn"], deck["tower"], deck["blade"])
    mode = tower_fore_aft_mode(deck["elastodyn"], deck["tower"], props, g=9.81)
    for key, ref in NOTE_TOWER_MODE.items():
        assert mode[key] == pytest.approx(ref, rel=0.005), key
    # P-delta softening -1.12e5 N/m; fixed-base frequency 0.350 Hz
    assert mode["k_qq"] - mode["k_elastic"] == pytest.approx(-1.12e5, rel=0.02)
    assert mode["frequency_fixed"] == pytest.approx(0.350, abs=0.002)


def test_condensed_tower_lengthens_the_pitch_period_as_the_4dof_model(ds):
    """Quasi-static mooring: rigid 28.22 s, with the tower FA mode as a 4th DOF 28.61 s
    (note §5); the Guyan condensation drops only the O(w^4) inertia term (~0.2 %)."""
    assert ds.attrs["build_tower_flexibility"] == "quasi_static"
    rigid = _rigid_tower_periods(ds, lines=False)
    flex = ds.natural_period_quasistatic.values
    assert rigid[2] == pytest.approx(28.22, rel=0.003)
    assert flex[2] == pytest.approx(28.61, rel=0.005)
    assert flex[1] == pytest.approx(rigid[1], rel=0.002)  # heave: tower barely couples


def _fresh_python(code):
    """Run ``code`` in a fresh interpreter (its own sys.modules) and return its stdout."""
    import subprocess
    import sys

    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=300
    )
    assert out.returncode == 0, out.stderr
    return out.stdout.split()


def test_reading_the_deck_does_not_import_rosco_toolbox_or_wisdem():
    """The model builder's deck reader and the case-deck writer load openfast_io without
    rosco's toolbox (which imports WISDEM, seconds per process) and still read the deck."""
    code = (
        "import sys\n"
        "from fowtwin.deck import read_deck\n"
        "from fowtwin.engines.openfast_base import _writer_class\n"
        "deck = read_deck()\n"
        "_writer_class()\n"
        "print(float(deck['elastodyn']['PtfmMass']) > 0, 'wisdem' in sys.modules,\n"
        "      'rosco.toolbox.utilities' in sys.modules)\n"
    )
    assert _fresh_python(code) == ["True", "False", "False"]


def test_openfast_io_reader_is_reloaded_with_rosco_for_the_discon_file():
    """A reader first loaded without rosco (no DISCON step) is loaded again with it for a
    caller that reads the DISCON file (the OpenFAST engine's base deck)."""
    code = (
        "from fowtwin.deck import openfast_io_module\n"
        "print(openfast_io_module('FAST_reader', rosco=False).ROSCO)\n"
        "print(openfast_io_module('FAST_reader', rosco=True).ROSCO)\n"
        "print(openfast_io_module('FAST_reader', rosco=False).ROSCO)\n"
    )
    assert _fresh_python(code) == ["False", "True", "True"]
