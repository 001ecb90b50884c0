"""TMD K and C schedules of the controllers (paper: eqs 8-10, fig. 9, Table 5).

Every controller holds K and C piecewise constant between updates:

* ``locked`` (a :data:`BASELINES` controller): the TMDs locked to the hull for the whole
  test, their only influence is their mass (the reference study's "fixed" case,
  :func:`fowtwin.engines.locked_schedule`); the baseline of every "v. locked" ratio.
* ``passive`` (a :data:`BASELINES` controller): one K and C for the whole test, the design
  tuning of one sea-state block (``schedule.passive_sea_state``): K commanded for the block's
  T_e through the calibration and C = 2ζ√(K m) with the block's lookup ζ.
* every other controller is a detection scheme (``pssc``, ``cssc``, ``fssc``, ``fssc_dswp``,
  ... of ``detection.schemes``): at each detector update the target TMD frequency is the
  detected wave frequency f_e = 1/T_e; K follows from it (eq. 8 through the calibration),
  the damping ratio ζ is read off the lookup table at T_e (interpolated between sea-state
  blocks) and C = 2ζ√(K m) (eq. 9) with the commanded K.

The per-TMD calibration f0 = a·k^b (eq. 10, Table 5) maps the target frequency to the
stiffness command of each TMD: k_i = (f0 / a_i)^(1/b_i). With the ideal calibration
a = 1/(2π√m), b = 1/2 this is exactly eq. 8. The lookup GA evaluates each ζ at this same
commanded K (:func:`fowtwin.lookup.commanded_stiffness`), so a schedule's C equals Table 4's
C at each block's T_e whatever the calibration. The equations themselves live in
:mod:`fowtwin.tmd` (:func:`~fowtwin.tmd.stiffness_command`,
:func:`~fowtwin.tmd.damping_from_ratio`, :func:`~fowtwin.tmd.ideal_calibration`); this module
only reads the calibration file (:func:`read_calibration`) and builds the schedules.
"""

from __future__ import annotations

import re

import numpy as np

from fowtwin.engines import TMDS, locked_schedule, make_schedule
from fowtwin.lookup import commanded_stiffness, interpolate_zeta
from fowtwin.tmd import damping_from_ratio

__all__ = [
    "BASELINES",
    "controller_schedule",
    "is_detector",
    "read_calibration",
    "schedule_on_grid",
]

#: The controllers that use no detector: TMDs locked (the study's "fixed" case) and the
#: passive design tuning. Every other controller name is a detection scheme.
BASELINES = ("locked", "passive")


def is_detector(controller):
    """True if ``controller`` retunes from a detector (any name but :data:`BASELINES`)."""
    return controller not in BASELINES


def controller_schedule(
    controller, lookup, *, calibration, mass, detection=None, passive_sea_state=None
):
    """K(t), C(t) of the three TMDs for one controller.

    Parameters
    ----------
    controller : str
        ``locked``, ``passive`` or the name of a detector controller.
    lookup : xarray.Dataset
        Damping lookup (``Te``, ``zeta`` on ``sea_state``; :func:`fowtwin.lookup.lookup_table`).
    calibration : Mapping
        ``a`` and ``b``, one per TMD or one for all (see
        :func:`fowtwin.tmd.calibrated_frequency`, eq. 10).
    mass : float
        TMD mass m (see :func:`fowtwin.tmd.damping_from_ratio`, eq. 9). [kg]
    detection : xarray.Dataset, optional
        Detector output (``Te_detected`` on ``time`` = update instants); required for the
        detector controllers.
    passive_sea_state : str, optional
        Block whose tuning the ``passive`` controller keeps; required for ``passive``. The
        detector controllers also start from it until their detector has a first estimate
        (before the first update, or while its window holds too few waves); without it they
        start from their first estimate.

    Returns
    -------
    xarray.Dataset
        ``stiffness``, ``damping`` on (``time``, ``tmd``) and ``locked`` from
        :func:`fowtwin.engines.make_schedule` (:func:`fowtwin.engines.locked_schedule` for
        ``locked``), plus ``Te`` [s] and ``target_frequency`` [Hz] on ``time`` (NaN when
        locked).

    Raises
    ------
    ValueError
        For a missing input, a passive sea state not in the lookup, or a non-finite detected
        period.
    """
    if not isinstance(controller, str) or not re.fullmatch(
        r"[a-z][a-z0-9_]*", controller
    ):
        raise ValueError(
            f"unknown controller {controller!r}: 'locked', 'passive' or a detection "
            "scheme name (lower-case letters, digits, _)"
        )
    if controller == "locked":
        sched = locked_schedule()
        te = np.array([np.nan])
        return _finish(sched, te, te.copy(), controller)
    if passive_sea_state is not None and (
        passive_sea_state not in lookup["sea_state"].values
    ):
        raise ValueError(
            f"passive_sea_state {passive_sea_state!r} is not in the lookup table "
            f"{list(lookup['sea_state'].values)}"
        )
    if controller == "passive":
        if passive_sea_state is None:
            raise ValueError(
                "the passive controller needs passive_sea_state (e.g. 'SS2')"
            )
        t = np.array([0.0])
        te = np.array([float(lookup["Te"].sel(sea_state=passive_sea_state))])
    else:
        t, te = _detected_periods(controller, detection, lookup, passive_sea_state)
    k = commanded_stiffness(te, calibration)
    zeta = interpolate_zeta(te, lookup)
    c = damping_from_ratio(zeta[:, None], k, mass)
    return _finish(make_schedule(t, k, c), te, 1.0 / te, controller)


def _detected_periods(controller, detection, lookup, passive_sea_state):
    """Update instants and tuned periods (n,) of a detector controller [s]."""
    if detection is None:
        raise ValueError(f"controller {controller!r} needs the detector output")
    t = detection["time"].values.astype(float)
    te = detection["Te_detected"].values.astype(float)
    valid = np.isfinite(te)
    if not valid.any():
        raise ValueError(f"the detector of {controller!r} produced no estimate at all")
    first = int(np.argmax(valid))
    if not valid[first:].all() or np.any(te[valid] <= 0):
        raise ValueError(
            f"detected periods of {controller!r} must be positive and finite after the "
            "first estimate"
        )
    # until the detector has its first estimate the TMDs keep the design tuning
    start_te = (
        float(lookup["Te"].sel(sea_state=passive_sea_state))
        if passive_sea_state
        else te[first]
    )
    te[:first] = start_te
    if t[0] > 0:
        t = np.concatenate([[0.0], t])
        te = np.concatenate([[start_te], te])
    return t, te


def _finish(sched, te, f0, controller):
    sched["Te"] = (
        "time",
        te,
        {"units": "s", "long_name": "wave period the TMDs are tuned to"},
    )
    sched["target_frequency"] = (
        "time",
        f0,
        {"units": "Hz", "long_name": "target TMD natural frequency f0 = 1/Te"},
    )
    sched.attrs["controller"] = controller
    return sched


def schedule_on_grid(schedule, time):
    """Values of a piecewise-constant schedule on a time grid (for plots and checks).

    Returns
    -------
    xarray.Dataset
        ``stiffness``, ``damping`` on (``time``, ``tmd``) at the requested times.
    """
    idx = (
        np.searchsorted(schedule["time"].values, np.asarray(time, float), side="right")
        - 1
    )
    out = schedule[["stiffness", "damping"]].isel(time=np.clip(idx, 0, None))
    return out.assign_coords(time=np.asarray(time, float))


def read_calibration(path):
    """Per-TMD calibration (a, b of :func:`fowtwin.tmd.calibrated_frequency`) from a file.

    The calibration is fitted by the characterization stage; this is its reader at the I/O
    edge.

    Parameters
    ----------
    path : str or path-like
        ``results/characterization/tmd_sid.nc`` (``calibration_a``, ``calibration_b`` on
        ``tmd``).

    Returns
    -------
    dict
        ``a`` and ``b`` lists ordered by TMD 1..3.

    Raises
    ------
    fowtwin.errors.DatasetError
        If the file is unreadable or lacks the calibration.
    ValueError
        If a TMD is missing or a coefficient is not positive and finite.
    """
    from fowtwin.io import read_dataset

    sid = read_dataset(path, required=["calibration_a", "calibration_b"], dims=["tmd"])
    absent = [n for n in TMDS if n not in sid["tmd"].values]
    if absent:
        raise ValueError(f"{path}: no calibration for TMD(s) {absent}")
    a = [float(sid["calibration_a"].sel(tmd=n)) for n in TMDS]
    b = [float(sid["calibration_b"].sel(tmd=n)) for n in TMDS]
    if not all(np.isfinite(v) and v > 0 for v in a + b):
        raise ValueError(
            f"{path}: calibration coefficients must be positive, got a={a}, b={b}"
        )
    return {"a": a, "b": b}


def run_case(test, schedule, *, fidelity, dt, name):
    """The engine case of one controller on one test: the test's elevation and the schedule.

    Returns
    -------
    fowtwin.engines.Case
    """
    from fowtwin.engines import Case

    elevation = test["Wave1Elev"].copy()
    return Case(
        elevation=elevation,
        schedule=schedule[["stiffness", "damping", "locked"]],
        fidelity=fidelity,
        dt=dt,
        name=name,
    )
