"""Tests of fowtwin.characterization (static, offset, free decay, TMD system identification)."""

import numpy as np
import pytest
import scipy.signal
import yaml
from _surrogate_model import CONFIG, built_model

from fowtwin import characterization as ch
from fowtwin import tmd


@pytest.fixture(scope="module")
def model():
    return built_model()


def test_static_table_lists_six_dofs(model):
    table = ch.static_table(model)
    assert list(table["DOF"]) == ["X", "Y", "Z", "RX", "RY", "RZ"]
    row = table.set_index("DOF")
    assert row.loc["RY", "value"] == pytest.approx(
        np.rad2deg(model.equilibrium[2].item())
    )
    assert not row.loc["Y", "modelled"]


def test_free_decay_energy_balance(model):
    """Energy lost = work of linear, quadratic and radiation-memory damping (and K's skew)."""
    dt = 0.02
    r = ch.free_decay(model, dof="heave", amplitude=2.0, duration=120.0, dt=dt)
    power = r.power_linear + r.power_quadratic + r.power_memory + r.power_antisymmetric
    dissipated = np.trapezoid(power.values, dx=dt)
    lost = float(r.energy[0] - r.energy[-1])
    assert lost > 0.5 * float(r.energy[0])
    assert dissipated == pytest.approx(lost, rel=1e-4)


def test_free_decay_periods_in_acceptance_band(model):
    ds = ch.free_decay_dataset(
        model, heave_amplitude=2.0, pitch_amplitude=3.0, duration=300.0, dt=0.05
    )
    heave, pitch = ds.period.sel(dof="heave").item(), ds.period.sel(dof="pitch").item()
    assert 20.4 <= heave <= 20.8
    assert 28.0 <= pitch <= 28.8
    # the quadratic drag makes damping grow with amplitude
    amp = ds.decay_amplitude.sel(dof="heave").values
    zeta = ds.decay_damping_ratio.sel(dof="heave").values
    ok = np.isfinite(amp)
    assert np.all(np.diff(zeta[ok]) < 0) and np.all(np.diff(amp[ok]) < 0)


def test_free_decay_without_drag_is_much_less_damped(model):
    kw = {"dof": "heave", "amplitude": 2.0, "duration": 120.0, "dt": 0.05}
    with_drag = ch.cycle_damping(ch.free_decay(model, **kw).displacement[:, 1].values)[
        1
    ]
    no_drag = ch.free_decay(model, quadratic_drag=False, **kw).displacement[:, 1].values
    assert ch.cycle_damping(no_drag)[1].mean() < 0.2 * with_drag[0]


def test_cycle_damping_and_period_of_a_damped_sinusoid():
    zeta, wn, dt = 0.03, 2 * np.pi / 20.0, 0.01
    t = np.arange(0, 400, dt)
    wd = wn * np.sqrt(1 - zeta**2)
    x = np.exp(-zeta * wn * t) * np.cos(wd * t)
    _amp, z = ch.cycle_damping(x)
    np.testing.assert_allclose(z, zeta, rtol=1e-3)
    assert ch.zero_upcrossing_period(x, dt) == pytest.approx(2 * np.pi / wd, rel=1e-4)


def test_sid_recovers_known_stiffness_and_damping():
    """Fixed-base TMD = an exact SDOF: the FFT fit must give K and C within 1 %."""
    ds = built_model()
    sid = ch.tmd_system_identification(
        ds,
        ch.SIDSettings(
            periods=[8.0, 20.0],
            zeta=0.05,
            duration=600.0,
            dt=0.05,
            force_rms=5e4,
            band=(0.01, 1.0),
            repeats=2,
            hull="fixed",
            seed=1,
        ),
    )
    np.testing.assert_allclose(
        sid.stiffness_identified, sid.stiffness_setpoint, rtol=0.01
    )
    np.testing.assert_allclose(sid.damping_identified, sid.damping_setpoint, rtol=0.01)
    m = float(ds.tmd_mass[0])
    np.testing.assert_allclose(sid.calibration_b, 0.5, rtol=0.01)
    np.testing.assert_allclose(
        sid.calibration_a, 1 / (2 * np.pi * np.sqrt(m)), rtol=0.02
    )


def test_sid_on_the_floating_hull_shifts_frequency_up():
    """On the free hull the TMD drags the hull along: lower effective mass, higher f0."""
    ds = built_model()
    sid = ch.tmd_system_identification(
        ds,
        ch.SIDSettings(
            periods=[8.0, 12.0],
            zeta=0.05,
            duration=600.0,
            dt=0.05,
            force_rms=5e4,
            band=(0.01, 1.0),
            repeats=3,
            hull="free",
            seed=2,
        ),
    )
    ratio = (sid.frequency_identified / sid.frequency_target).values
    assert np.all(ratio > 1.0) and np.all(ratio < 1.1)
    assert np.all(sid.mass_identified < ds.tmd_mass.values[:, None])


def test_fit_sdof_exact_transfer_function():
    k, c, m, dt, n = 2.0e5, 3.0e4, 7.0e5, 0.05, 8192
    rng = np.random.default_rng(0)
    force = ch.pink_noise(n, dt, rms=1.0, band=(0.01, 2.0), rng=rng)
    f = np.fft.rfftfreq(n, dt)
    w = 2 * np.pi * f
    stroke = np.fft.irfft(np.fft.rfft(force) / (k - m * w**2 + 1j * w * c), n)
    fit = ch.fit_sdof(force, stroke, dt, band=(0.02, 0.5))
    assert fit["stiffness"] == pytest.approx(k, rel=1e-6)
    assert fit["damping"] == pytest.approx(c, rel=1e-6)
    assert fit["mass"] == pytest.approx(m, rel=1e-6)
    assert fit["frequency"] == pytest.approx(tmd.natural_frequency(k, m), rel=1e-6)


def test_pink_noise_has_one_over_f_spectrum():
    rng = np.random.default_rng(3)
    x = ch.pink_noise(2**16, 0.05, rms=2.0, band=(0.05, 2.0), rng=rng)
    assert np.std(x) == pytest.approx(2.0)
    f, p = scipy.signal.welch(x, fs=20.0, nperseg=4096)
    sel = (f > 0.1) & (f < 1.5)
    slope = np.polyfit(np.log(f[sel]), np.log(p[sel]), 1)[0]
    assert slope == pytest.approx(-1.0, abs=0.1)


def test_mooring_offset_test(model):
    off = ch.mooring_offset_test(model, [-2.0, 0.0, 2.0, 10.0])
    t = off.fairlead_tension.values
    np.testing.assert_allclose(t[1], model.equilibrium_tension.values, rtol=1e-4)
    assert t[3, 0] > t[2, 0] > t[1, 0] > t[0, 0]  # the bow line tightens downwind
    assert t[3, 1] < t[1, 1]
    np.testing.assert_allclose(t[:, 1], t[:, 2], rtol=1e-9)
    slope = (off.surge_force[2] - off.surge_force[0]).item() / 4.0
    assert -slope == pytest.approx(model.mooring_stiffness[0, 0].item(), rel=0.03)


def test_sid_settings_from_the_config():
    section = yaml.safe_load(CONFIG.read_text())["characterization"]["tmd_sid"]
    settings = ch.SIDSettings.from_config(section)
    assert settings.periods == tuple(float(t) for t in section["periods_s"])
    assert settings.duration == section["duration_s"]
    assert settings.force_rms == section["force_rms_N"]
    assert settings.band == tuple(section["band_hz"])
    assert (settings.hull, settings.seed) == (section["hull"], section["seed"])
    with pytest.raises(ValueError, match="hull must be"):
        ch.SIDSettings.from_config({**section, "hull": "wall"})
