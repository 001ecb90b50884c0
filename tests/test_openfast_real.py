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
