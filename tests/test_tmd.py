"""Tests of fowtwin.tmd (eqs. 8-10)."""

import numpy as np
import pytest

from fowtwin import tmd


def test_stiffness_from_period_eq8():
    # K = omega^2 m: a 686 t mass at 2 pi s period has K = 686 kN/m
    assert tmd.stiffness_from_period(2 * np.pi, 686000.0) == pytest.approx(686000.0)
    k = tmd.stiffness_from_period(np.array([10.0, 20.0]), 686000.0)
    assert k[0] / k[1] == pytest.approx(4.0)


def test_frequency_and_period_invert_eq8():
    f = np.array([0.05, 0.1, 0.3])
    k = tmd.stiffness_from_period(1 / f, 500.0)
    np.testing.assert_allclose(tmd.natural_frequency(k, 500.0), f)
    np.testing.assert_allclose(tmd.natural_period(k, 500.0), 1 / f)


def test_damping_ratio_inverts_eq9():
    k, m = 2.0e6, 686000.0
    c = tmd.damping_from_ratio(0.064, k, m)
    assert c == pytest.approx(2 * 0.064 * np.sqrt(k * m))
    assert tmd.damping_ratio(c, k, m) == pytest.approx(0.064)


def test_calibration_fit_recovers_a_and_b():
    rng = np.random.default_rng(4)
    k = np.sort(rng.uniform(1e4, 1e6, 12))
    f = 0.1687 * k**0.4011
    fit = tmd.fit_calibration(k, f)
    assert fit["a"] == pytest.approx(0.1687, rel=1e-9)
    assert fit["b"] == pytest.approx(0.4011, rel=1e-9)
    assert fit["rms_log_residual"] < 1e-12


def test_calibration_round_trip():
    k = np.array([3e4, 2e5, 9e5])
    f0 = tmd.calibrated_frequency(k, 0.19, 0.37)
    np.testing.assert_allclose(
        tmd.stiffness_for_frequency(f0, 0.19, 0.37), k, rtol=1e-12
    )


def test_ideal_spring_mass_calibration_has_exponent_one_half():
    m = 686000.0
    k = np.geomspace(1e4, 1e7, 8)
    fit = tmd.fit_calibration(k, tmd.natural_frequency(k, m))
    assert fit["b"] == pytest.approx(0.5)
    assert fit["a"] == pytest.approx(1 / (2 * np.pi * np.sqrt(m)))


def test_ideal_calibration_is_eq8():
    cal = tmd.ideal_calibration(686000.0)
    f0 = np.array([1 / 8.0, 1 / 13.0])
    k = tmd.stiffness_command(f0, [cal["a"]] * 3, [cal["b"]] * 3)
    np.testing.assert_allclose(
        k, ((2 * np.pi * f0) ** 2 * 686000.0)[:, None] * np.ones(3)
    )


def test_stiffness_command_inverts_calibration():
    a, b = [0.1687, 0.1938, 0.1789], [0.4011, 0.3714, 0.3957]  # Table 5 of the study
    f0 = np.linspace(0.07, 0.12, 5)
    k = tmd.stiffness_command(f0, a, b)
    for i in range(3):
        np.testing.assert_allclose(
            tmd.calibrated_frequency(k[:, i], a[i], b[i]), f0, rtol=1e-12
        )


@pytest.mark.parametrize(
    ("func", "args", "match"),
    [
        (tmd.stiffness_from_period, (0.0, 1.0), "period must be positive"),
        (tmd.stiffness_from_period, (10.0, -1.0), "mass must be positive"),
        (tmd.damping_from_ratio, (-0.1, 1.0, 1.0), "zeta must be >= 0"),
        (tmd.damping_ratio, (np.nan, 1.0, 1.0), "damping must be >= 0"),
        (tmd.stiffness_for_frequency, (0.1, 0.2, 0.0), "exponent b"),
        (tmd.fit_calibration, ([1.0, 1.0], [0.1, 0.2]), "two distinct"),
        (tmd.ideal_calibration, (0.0,), "mass must be positive"),
    ],
)
def test_bad_input_is_rejected(func, args, match):
    with pytest.raises(ValueError, match=match):
        func(*args)
