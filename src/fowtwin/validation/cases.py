"""The reference cases of the surrogate's validation, built from the ``validation`` config.

Case names (the ``{vcase}`` of ``results/validation/{engine}/{vcase}.nc``):

- ``{SS}_{level}``: the sea state ``SS`` (a ``sea_states`` block) for ``lead_in_s +
  duration_s`` from rest, the three TMDs tuned to ``tuning_period_factor`` times the
  block's Tp (eq. 8) at the damping
  ratio of ``level`` (``zeta.light`` or ``zeta.heavy``, eq. 9), full fidelity;
- ``scheduled``: the sea ``scheduled.sea_state`` with a K/C schedule that steps through
  ``scheduled.periods_s`` and ``scheduled.zeta`` every ``scheduled.window_s``;
- ``simplified``: the ``{simplified}_light`` case at the simplified fidelity (the study's
  fig 7: simplified against full OpenFAST, with the CPU-time ratio);
- ``decay``: TMDs locked, still water for ``decay.duration_s``: the hull starts at the
  deck's initial pose (OpenFAST's start, the surrogate's ``initial_state="deck"``) and
  decays to the static equilibrium in heave, pitch and surge (the locked free-decay
  periods of both engines).

The wave trains come from the study's own synthesis (eq. 1) with ``validation.seed``, so a
case is fully determined by the config; its :attr:`fowtwin.engines.Case.case_id` is recorded
in every reference file and checked when a committed reference is used.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import xarray as xr

from fowtwin.engines import Case, constant_schedule, locked_schedule, make_schedule
from fowtwin.tmd import damping_from_ratio, stiffness_from_period
from fowtwin.waves import sea_state_train

__all__ = [
    "CASE_KINDS",
    "case_names",
    "compact_reference",
    "reference_for_case",
    "validation_case",
]

#: Damping levels of the sea-state cases (keys of ``validation.zeta``).
LEVELS = ("light", "heavy")

#: Kinds of validation case besides the sea-state ones.
CASE_KINDS = ("sea_state", "scheduled", "simplified", "decay")

#: Channels kept in a compact reference copy (besides the elevation and the schedule): the
#: compared ones; the scheduled case also keeps every TMD's stroke, velocity and force (the
#: K and C they recover).
COMPACT_CHANNELS = ("PtfmSurge", "PtfmHeave", "PtfmPitch", "TwrBsMyt", "SStC1_ZQ")
SCHEDULED_CHANNELS = (
    *COMPACT_CHANNELS[:4],
    *(f"SStC{n}_{q}" for q in ("ZQ", "ZQD", "Fzl") for n in (1, 2, 3)),
)


def case_names(validation: Mapping):
    """Names of the validation cases of a ``validation`` config section, in order. (list)"""
    names = [f"{ss}_{lv}" for ss in validation["sea_states"] for lv in LEVELS]
    return [*names, "scheduled", "simplified", "decay"]


def _train(sea_state, spec, validation, synthesis):
    duration = float(validation["lead_in_s"]) + float(validation["duration_s"])
    ds = sea_state_train(
        sea_state,
        spec,
        seed=int(validation["seed"]),
        duration=duration + float(synthesis["dt"]),
        dt=float(synthesis["dt"]),
        **{k: v for k, v in synthesis.items() if k != "dt"},
    )
    return ds["Wave1Elev"].sel(time=slice(0.0, duration + 1e-9))


def _schedule(validation, mass):
    sch = validation["scheduled"]
    periods = np.asarray(sch["periods_s"], float)
    zeta = np.asarray(sch["zeta"], float)
    if periods.shape != zeta.shape:
        raise ValueError(
            "validation.scheduled: periods_s and zeta must have the same length, got "
            f"{periods.size} and {zeta.size}"
        )
    k = stiffness_from_period(periods, mass)
    c = damping_from_ratio(zeta, k, mass)
    times = np.arange(periods.size) * float(sch["window_s"])
    return make_schedule(times, k[:, None] * np.ones(3), c[:, None] * np.ones(3))


def validation_case(name, validation, sea_states, synthesis, *, tmd_mass):
    """The :class:`fowtwin.engines.Case` of validation case ``name``.

    Parameters
    ----------
    name : str
        One of :func:`case_names`.
    validation : Mapping
        The ``validation`` config section.
    sea_states : Mapping
        The ``sea_states`` config section (Hs [m], Tp [s], gamma, f_low/f_high [Hz]).
    synthesis : Mapping
        Wave-synthesis settings (``fowtwin.workflow.synthesis``: dt [s], n_components, ...).
    tmd_mass : float
        Mass of each TMD [kg].

    Returns
    -------
    fowtwin.engines.Case

    Raises
    ------
    ValueError
        For an unknown case name or inconsistent schedule lists.
    """
    if name not in case_names(validation):
        raise ValueError(
            f"unknown validation case {name!r}; known: {case_names(validation)}"
        )
    dt = float(validation["dt"])
    if name == "decay":
        step = float(synthesis["dt"])
        n = int(round(float(validation["decay"]["duration_s"]) / step))
        t = np.arange(n + 1) * step
        calm = xr.DataArray(np.zeros(t.size), coords={"time": t}, dims="time")
        return Case(calm, locked_schedule(), "full", dt, name=name)
    if name == "scheduled":
        ss = validation["scheduled"]["sea_state"]
        eta = _train(ss, sea_states[ss], validation, synthesis)
        return Case(eta, _schedule(validation, tmd_mass), "full", dt, name=name)
    if name == "simplified":
        ss, level, fidelity = validation["simplified"], "light", "simplified"
    else:
        ss, level = name.rsplit("_", 1)
        fidelity = "full"
    period = float(validation["tuning_period_factor"]) * float(sea_states[ss]["Tp"])
    k = stiffness_from_period(period, tmd_mass)
    c = damping_from_ratio(float(validation["zeta"][level]), k, tmd_mass)
    eta = _train(ss, sea_states[ss], validation, synthesis)
    return Case(eta, constant_schedule([k] * 3, [c] * 3), fidelity, dt, name=name)


def compact_reference(run, case, *, step=2, start_s=0.0, cpu_s=None):
    """A compact copy of a reference run for ``tests/data``: float32, the compared channels
    every ``step``-th sample from ``start_s`` on, with the case's elevation (full rate, from
    0) and schedule.

    Parameters
    ----------
    run : xarray.Dataset
        The harvested OpenFAST run of ``case``.
    case : fowtwin.engines.Case
    step : int
        Decimation of the output channels (their content is below 0.5 Hz). [-]
    start_s : float
        First time kept of the channels (the lead-in is not analysed). [s]
    cpu_s : float, optional
        CPU time of the OpenFAST run (its case folder's stamp). [s]

    Returns
    -------
    xarray.Dataset
        ``Wave1Elev_input`` on ``input_time``, ``stiffness``/``damping`` on
        (``schedule_time``, ``tmd``), the channels on ``time``; the run's attrs.
    """
    names = SCHEDULED_CHANNELS if case.name == "scheduled" else COMPACT_CHANNELS
    keep = [c for c in names if c in run]
    out = run[keep].sel(time=slice(float(start_s) - 1e-9, None))
    out = out.isel(time=slice(None, None, int(step))).astype("float32")
    eta = case.elevation.astype("float32").rename({"time": "input_time"})
    out["Wave1Elev_input"] = eta
    out["stiffness"] = case.schedule["stiffness"].rename({"time": "schedule_time"})
    out["damping"] = case.schedule["damping"].rename({"time": "schedule_time"})
    out["locked"] = case.schedule["locked"]
    keep_attrs = (
        "engine",
        "engine_version",
        "fidelity",
        "case_name",
        "openfast_wall_s",
    )
    out.attrs = {k: run.attrs[k] for k in keep_attrs if k in run.attrs}
    out.attrs.update(
        case_id=case.case_id,
        openfast_cpu_s=float(
            cpu_s if cpu_s is not None else run.attrs.get("openfast_cpu_s", np.nan)
        ),
        # the settings of the run (its provenance: engine.openfast, deck, TMD mass)
        openfast_config_yaml=str(run.attrs.get("config_yaml", "")),
    )
    return out


#: Largest difference between a compact reference's float32 elevation and the case's, as a
#: share of the case's largest |elevation| (float32 rounding is 6e-8; CPUs differ by ~1e-15).
ELEVATION_MATCH = 1e-6


def _holds_inputs_of(ds, case):
    """Whether a compact reference was made for ``case``'s inputs, to float precision.

    :attr:`fowtwin.engines.Case.case_id` hashes the exact bits of the synthesised elevation,
    which differ in the last digits between machines (the CPU's SIMD paths in NumPy's FFT
    and sums); the committed references then still hold the same case. Compared: the
    elevation on the same time grid (to :data:`ELEVATION_MATCH`), the schedule's switch
    instants, stiffness and damping (to 1e-9) and lock flags, and the fidelity. (bool)
    """
    if "Wave1Elev_input" not in ds or ds.attrs.get("fidelity") != case.fidelity:
        return False
    eta, ref = case.elevation, ds["Wave1Elev_input"]
    t_ref = ds["input_time"].values
    if t_ref.shape != eta["time"].shape or not np.allclose(
        t_ref, eta["time"].values, rtol=0, atol=1e-9
    ):
        return False
    scale = max(float(np.abs(eta.values).max()), 1e-12)
    if np.abs(ref.values.astype(float) - eta.values).max() > ELEVATION_MATCH * scale:
        return False
    sched = case.schedule
    for name in ("stiffness", "damping"):
        if name not in ds or ds[name].shape != sched[name].shape:
            return False
        if not np.allclose(ds[name].values, sched[name].values, rtol=1e-9, atol=0):
            return False
    return np.allclose(
        ds["schedule_time"].values, sched["time"].values, rtol=0, atol=1e-9
    ) and np.array_equal(
        np.asarray(ds["locked"].values, bool), np.asarray(sched["locked"].values, bool)
    )


def reference_for_case(ds, case, *, source, start_s=0.0, cpu_s=None):
    """The compact reference of ``case`` from a run or a committed copy (``ds``).

    Parameters
    ----------
    ds : xarray.Dataset
        A harvested OpenFAST run of ``case`` or its compact copy.
    case : fowtwin.engines.Case
    source : str
        Where ``ds`` came from (named in errors).
    start_s, cpu_s : float
        First time kept and the run's CPU time when compacting a run
        (:func:`compact_reference`). [s]

    Returns
    -------
    xarray.Dataset
        See :func:`compact_reference`.

    Raises
    ------
    ValueError
        If ``ds`` was made for another case (another config), or is not an OpenFAST run. A
        compact reference whose ``case_id`` differs only through the last bits of the
        elevation (another machine) is accepted (:func:`_holds_inputs_of`).
    """
    made_for = ds.attrs.get("case_id")
    if made_for != case.case_id and not _holds_inputs_of(ds, case):
        raise ValueError(
            f"{source}: this OpenFAST reference was made for case {made_for}, but the config "
            f"defines validation case {case.name!r} as {case.case_id} (validation, "
            "sea_states, waves or tmd.mass changed); run the references on your OpenFAST "
            "with validation.reference: openfast"
        )
    if ds.attrs.get("engine") != "openfast":
        raise ValueError(
            f"{source}: not an OpenFAST run (engine {ds.attrs.get('engine')!r})"
        )
    if "Wave1Elev_input" in ds:
        return ds
    return compact_reference(ds, case, start_s=start_s, cpu_s=cpu_s)
