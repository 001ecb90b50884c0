"""Against a real OpenFAST executable (``$FOWTWIN_OPENFAST`` or ``openfast`` on PATH).

A 60 s case with a scheduled K/C of the three hull TMDs runs through the whole engine
(deck, run, checks, harvest); the harvested strokes, velocities and forces must recover the
commanded K and C of every TMD in every schedule window (least squares
F = K u + C u' + F0 per window, within 1 %). That proves that the ROSCO open-loop file, the
avrSWAP group indices and the StC files work together in stock OpenFAST v5 + ROSCO.
"""

import numpy as np
import pytest
import xarray as xr

from fowtwin.engines import Case, get_engine, make_schedule
from fowtwin.engines import openfast as of

EXE = of.find_executable(None)

pytestmark = [
    pytest.mark.openfast,
    pytest.mark.slow,
    pytest.mark.skipif(
        EXE is None,
        reason="no OpenFAST executable: set $FOWTWIN_OPENFAST or put `openfast` on PATH",
    ),
]

SWITCHES = (0.0, 20.0, 40.0)
STIFFNESS = np.array(
    [[1.0e6, 1.2e6, 1.2e6], [3.0e6, 2.5e6, 2.5e6], [0.6e6, 0.8e6, 0.8e6]]
)
DAMPING = np.array(
    [[1.0e5, 2.0e5, 2.0e5], [1.0e6, 0.6e6, 0.6e6], [3.0e5, 1.5e5, 1.5e5]]
)


def _waves(duration, dt, seed=7):
    """Irregular waves of about 4 m Hs between 6 and 16 s (seeded sum of cosines)."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration + dt / 2, dt)
    f = rng.uniform(1 / 16, 1 / 6, 40)
    a = np.full(40, 4.0 / 4 / np.sqrt(40 / 2))  # 4 sqrt(m0) = 4 m
    p = rng.uniform(0, 2 * np.pi, 40)
    eta = (a[:, None] * np.cos(2 * np.pi * f[:, None] * t + p[:, None])).sum(axis=0)
    return xr.DataArray(eta, coords={"time": t}, dims="time", name="Wave1Elev")


def fit_stiffness_damping(force, stroke, velocity):
    """Least-squares K, C (and offset F0) of force = K stroke + C velocity + F0."""
    a = np.column_stack([stroke, velocity, np.ones_like(stroke)])
    (k, c, _), *_ = np.linalg.lstsq(a, force, rcond=None)
    return k, c


@pytest.fixture(scope="module")
def scheduled_run(tmp_path_factory):
    case = Case(
        _waves(60.0, 0.1),
        make_schedule(SWITCHES, STIFFNESS, DAMPING),
        fidelity="simplified",
        dt=0.05,
        name="real-scheduled",
    )
    work = tmp_path_factory.mktemp("openfast")
    engine = get_engine(
        "openfast",
        executable=str(EXE),
        work_dir=str(work),
        timeout_s=1800,
        tmd_mass=686000.0,
    )
    return case, engine.simulate(case)


def test_scheduled_tmds_follow_the_commanded_k_and_c(scheduled_run):
    case, ds = scheduled_run
    t = ds["time"].values
    edges = (*SWITCHES, case.tmax)
    for w in range(len(SWITCHES)):
        # every sample of the window, the switch instant included: the new K and C must act
        # from t_i on (the schedule file's breakpoint pairs make ROSCO step there)
        sel = (t >= edges[w] - 1e-9) & (
            (t < edges[w + 1] - 1e-9) | (w == len(SWITCHES) - 1)
        )
        for i, n in enumerate((1, 2, 3)):
            u = ds[f"SStC{n}_ZQ"].values[sel]
            v = ds[f"SStC{n}_ZQD"].values[sel]
            f = ds[f"SStC{n}_Fzl"].values[sel]  # along the TMD axis
            assert np.std(u) > 1e-3, f"TMD {n} hardly moves in window {w}"
            k, c = fit_stiffness_damping(f, u, v)
            assert k == pytest.approx(STIFFNESS[w, i], rel=0.01), (w, n)
            assert c == pytest.approx(DAMPING[w, i], rel=0.01), (w, n)


def test_real_run_is_sane_and_stamped(scheduled_run):
    case, ds = scheduled_run
    assert ds.attrs["engine"] == "openfast" and "OpenFAST" in ds.attrs["engine_version"]
    assert ds.sizes["time"] == round(case.tmax / case.dt) + 1
    assert abs(float(ds["PtfmHeave"].mean())) < 2.0
    # OpenFAST drops the mean of the supplied elevation but reproduces the series itself
    # (openfast-interface note section 1); the output is at the platform reference point
    eta_in = case.elevation.interp(time=ds["time"]).values
    eta_out = ds["Wave1Elev"].values
    assert np.corrcoef(eta_in, eta_out)[0, 1] > 0.99


# --- locked TMDs and end stops (issue 15) -----------------------------------------------------


def _engine(tmp_path_factory, **settings):
    return get_engine(
        "openfast",
        executable=str(EXE),
        work_dir=str(tmp_path_factory.mktemp("openfast")),
        timeout_s=1800,
        tmd_mass=686000.0,
        **settings,
    )


def test_locked_run_reproduces_the_locked_free_decay_periods(tmp_path_factory):
    """StCs off and the deck's own ballast: after a wave burst the hull oscillates at the
    locked free-decay periods of the characterization stage (within 3 %: the surrogate's
    decay and OpenFAST's deck differ in their hydrodynamic models, not in the lock)."""
    from _records import burst_elevation
    from _surrogate_model import built_model

    from fowtwin.characterization.decay import (
        free_decay_dataset,
        zero_upcrossing_period,
    )
    from fowtwin.engines import locked_schedule

    case = Case(
        burst_elevation(300.0),
        locked_schedule(),
        fidelity="simplified",
        dt=0.05,
        name="locked",
    )
    ds = _engine(tmp_path_factory).simulate(case)
    for n in (1, 2, 3):
        np.testing.assert_array_equal(ds[f"SStC{n}_ZQ"].values, 0.0)
        assert np.abs(ds[f"SStC{n}_Fzl"].values).max() < 1e-6
    decay = free_decay_dataset(
        built_model(), heave_amplitude=2.0, pitch_amplitude=3.0, duration=600.0
    )
    tail = ds["time"].values > 120.0
    for dof, ch in (("heave", "PtfmHeave"), ("pitch", "PtfmPitch")):
        x = ds[ch].values[tail]
        period = zero_upcrossing_period(x - x.mean(), 0.05)
        assert period == pytest.approx(float(decay["period"].sel(dof=dof)), rel=0.03)


def test_end_stops_bound_a_lightly_damped_stroke(tmp_path_factory, caplog):
    """zeta = 0.02 at SS2's period drives the strokes past a 1 m limit: the stops bound
    them near the limit, the stop force K u + C u' - Fzl is K_S (|u| - L) past the stops and
    0 inside, and the surrogate flags the same case."""
    from _surrogate_model import built_model

    from fowtwin.engines import constant_schedule
    from fowtwin.engines import surrogate as sg

    limit, ks, cs = 1.0, 1.0e7, 1.0e6
    k = (2 * np.pi / 10.6) ** 2 * 686000.0
    c = 2 * 0.02 * np.sqrt(k * 686000.0)
    case = Case(
        _waves(300.0, 0.1, seed=11),
        constant_schedule([k] * 3, [c] * 3),
        fidelity="simplified",
        dt=0.05,
        name="stops",
    )
    engine = _engine(
        tmp_path_factory, stroke_limit=limit, stop_stiffness=ks, stop_damping=cs
    )
    ds = engine.simulate(case)
    free = sg.simulate(case, model=built_model(), stroke_limit=limit)
    for n in (1, 2, 3):
        u = ds[f"SStC{n}_ZQ"].values
        v = ds[f"SStC{n}_ZQD"].values
        stop = k * u + c * v - ds[f"SStC{n}_Fzl"].values
        beyond = np.abs(u) > limit
        assert beyond.any(), f"TMD {n} never reaches the stops"
        # bounded near the limit: the penetration of a 686 t mass into a 1e7 N/m stop
        assert np.abs(u).max() < 1.5 * limit
        assert np.abs(u).max() < 0.6 * np.abs(free[f"SStC{n}_ZQ"].values).max()
        spring = -ks * (u - np.sign(u) * limit)
        outward = np.sign(u) * v > 0
        model = np.where(beyond, spring - np.where(outward, cs * v, 0.0), 0.0)
        scale = np.abs(model).max()
        assert np.abs(stop - model).max() < 0.05 * scale
        assert np.abs(stop[np.abs(u) < 0.95 * limit]).max() < 0.01 * scale
    assert sum(free.attrs["stroke_excursions"]) > 0
