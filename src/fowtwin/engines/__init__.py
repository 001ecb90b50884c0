"""Simulation engines behind one interface (DESIGN §3).

A :class:`Case` is one simulation request: the wave elevation at the platform, a TMD
schedule (stiffness and damping of each of the three hull TMDs, piecewise constant between
controller updates), the fidelity, and the time step. A schedule from :func:`locked_schedule`
(``locked`` = 1) holds the TMDs locked to the hull for the whole run: their only influence is
their mass (the reference study's "fixed" case); both engines simulate it exactly (no spring
stands in for the lock).

:func:`get_engine` ``(name, **settings)`` returns an engine object; every engine has

* ``name`` and ``version`` (recorded as the ``engine``/``engine_version`` attrs);
* ``simulate(case) -> xarray.Dataset`` with OpenFAST channel names and units
  (``PtfmSurge`` [m], ``PtfmHeave`` [m], ``PtfmPitch`` [degree], ``TwrBsMyt`` [kN m],
  ``Wave1Elev`` [m], ``SStC{n}_ZQ`` [m], ``SStC{n}_ZQD`` [m s-1], ``SStC{n}_Fzi`` [N]) on
  coordinate ``time`` [s], and attrs ``engine``, ``engine_version``, ``fidelity``, ``case_id``;
* ``simulate_batch(cases) -> list[xarray.Dataset]`` (the GAs pass a whole population; the
  surrogate vectorises it, OpenFAST runs one process per case);
* ``simulate_constant(elevation, stiffness, damping, *, dt, fidelity, channels)`` -> one
  Dataset of the channels on (``case``, ``time``) for P constant K/C sets on one record (the
  lookup GA's population).

The settings are the engine's (see :data:`ENGINES`): the surrogate takes ``model`` and
``tmd_mass``; OpenFAST the keys of ``engine.openfast`` (except ``retries``) plus
``work_dir``, ``deck_dir``, ``tmd_mass`` and ``stc_files``. An unknown key is an error that
lists the valid ones.
"""

from __future__ import annotations

import hashlib
import importlib
from dataclasses import dataclass, field

import numpy as np
import xarray as xr

__all__ = [
    "CHANNELS",
    "ENGINES",
    "FIDELITIES",
    "TMDS",
    "Case",
    "check_gains",
    "check_settings",
    "constant_schedule",
    "get_engine",
    "locked_schedule",
    "make_schedule",
]

#: Engine name -> ``module:class`` of the engine object :func:`get_engine` builds.
ENGINES = {
    "surrogate": "fowtwin.engines.surrogate:SurrogateEngine",
    "openfast": "fowtwin.engines.openfast:OpenFASTEngine",
}

#: Model fidelities every engine accepts.
FIDELITIES = ("full", "simplified")

#: TMD numbers (hull columns 1..3, OpenFAST SStC numbering).
TMDS = (1, 2, 3)

#: Output channels every engine returns (OpenFAST names).
CHANNELS = (
    "Wave1Elev",
    "PtfmSurge",
    "PtfmHeave",
    "PtfmPitch",
    "TwrBsMyt",
    *(f"SStC{n}_{q}" for q in ("ZQ", "ZQD", "Fzi") for n in TMDS),
)


def get_engine(name, **settings):
    """The engine registered under ``name``, built with its ``settings``.

    Parameters
    ----------
    name : {"surrogate", "openfast"}
        A key of :data:`ENGINES` (``auto`` is resolved by :func:`resolve_engine` first).
    **settings
        The engine's settings (module docstring); every key must be one it knows.

    Returns
    -------
    object
        With ``name``, ``version``, ``simulate``, ``simulate_batch`` and
        ``simulate_constant``.

    Raises
    ------
    KeyError
        If ``name`` is not one of :data:`ENGINES`.
    TypeError
        If a setting is unknown or a required one is missing (the message lists them).
    """
    try:
        target = ENGINES[name]
    except KeyError:
        raise KeyError(
            f"unknown engine {name!r}; known engines: {sorted(ENGINES)}"
        ) from None
    module, cls = target.split(":")
    return getattr(importlib.import_module(module), cls)(**settings)


def check_settings(engine, settings, valid, required=()):
    """Raise unless ``settings`` holds only ``valid`` keys and every ``required`` one.

    Raises
    ------
    TypeError
        Naming the engine, the offending keys and the valid ones.
    """
    unknown = sorted(set(settings) - set(valid))
    if unknown:
        raise TypeError(
            f"{engine} engine: unknown setting(s) {unknown}; valid settings: "
            f"{sorted(valid)}"
        )
    missing = [k for k in required if settings.get(k) is None]
    if missing:
        raise TypeError(
            f"{engine} engine: missing required setting(s) {missing}; valid settings: "
            f"{sorted(valid)}"
        )


def check_gains(stiffness, damping, where=""):
    """Raise unless every TMD stiffness is positive and finite and every damping is
    non-negative and finite (the one home of this check: schedules and batches).

    Parameters
    ----------
    stiffness, damping : numpy.ndarray
        K [N m-1] and C [N s m-1], any equal shapes.
    where : str
        Prefix of the message (e.g. ``"case 1a2b: "``).

    Raises
    ------
    ValueError
        Quoting the first offending value.
    """
    k = np.asarray(stiffness, dtype=float)
    c = np.asarray(damping, dtype=float)
    bad_k = ~(np.isfinite(k) & (k > 0))
    if np.any(bad_k):
        raise ValueError(
            f"{where}TMD stiffness must be positive and finite [N m-1], got "
            f"{k[bad_k][0]!r}"
        )
    bad_c = ~(np.isfinite(c) & (c >= 0))
    if np.any(bad_c):
        raise ValueError(
            f"{where}TMD damping must be non-negative and finite [N s m-1], got "
            f"{c[bad_c][0]!r}"
        )


def make_schedule(time, stiffness, damping):
    """A TMD schedule: stiffness and damping per TMD, each row holding from its time on.

    Parameters
    ----------
    time : array-like, shape (n,)
        Controller update instants, strictly increasing, the first one 0. [s]
    stiffness : array-like, shape (n, 3) or (3,)
        Spring stiffness K of TMDs 1..3 from each instant on. [N m-1]
    damping : array-like, shape (n, 3) or (3,)
        Damping coefficient C of TMDs 1..3 from each instant on. [N s m-1]

    Returns
    -------
    xarray.Dataset
        ``stiffness`` and ``damping`` on dims (``time``, ``tmd``) and ``locked`` = 0 (the
        TMDs move; see :func:`locked_schedule`).

    Raises
    ------
    ValueError
        If times are not increasing from 0, a stiffness is not positive and finite, or a
        damping is negative or not finite.
    """
    t = np.atleast_1d(np.asarray(time, dtype=float))
    k = np.broadcast_to(np.asarray(stiffness, dtype=float), (t.size, len(TMDS))).copy()
    c = np.broadcast_to(np.asarray(damping, dtype=float), (t.size, len(TMDS))).copy()
    if t[0] != 0 or np.any(np.diff(t) <= 0):
        raise ValueError("schedule times must start at 0 s and increase strictly")
    check_gains(k, c)
    return _schedule_dataset(t, k, c, locked=False)


def locked_schedule():
    """The schedule of TMDs locked to the hull for the whole run (``locked`` = 1).

    A locked TMD has no spring or damper: its only influence on the dynamics is its mass,
    which rides with the hull (the reference study's "fixed" case). ``stiffness`` and
    ``damping`` are NaN (nothing is commanded).

    Returns
    -------
    xarray.Dataset
        As :func:`make_schedule`, one row at 0 s.
    """
    nan = np.full((1, len(TMDS)), np.nan)
    return _schedule_dataset(np.array([0.0]), nan, nan.copy(), locked=True)


def _schedule_dataset(t, k, c, *, locked):
    return xr.Dataset(
        {
            "stiffness": (("time", "tmd"), k),
            "damping": (("time", "tmd"), c),
            "locked": ((), np.int8(locked)),
        },
        coords={"time": t, "tmd": np.array(TMDS)},
    )


def schedule_is_locked(schedule):
    """True if ``schedule`` (a :func:`make_schedule`/:func:`locked_schedule` dataset) locks
    the TMDs; a dataset without ``locked`` is an error.

    Raises
    ------
    ValueError
        If the dataset has no ``locked`` variable.
    """
    if "locked" not in schedule.variables:
        raise ValueError(
            "TMD schedule lacks the 'locked' flag (build it with make_schedule or "
            "locked_schedule)"
        )
    return bool(int(schedule["locked"].values))


def constant_schedule(stiffness, damping):
    """A schedule that holds one K and C per TMD for the whole run (see :func:`make_schedule`)."""
    return make_schedule([0.0], stiffness, damping)


@dataclass(frozen=True)
class Case:
    """One simulation request.

    Parameters
    ----------
    elevation : xarray.DataArray
        Wave elevation at the platform centre on a uniform ``time`` coordinate starting at 0
        (``Wave1Elev``). [m]
    schedule : xarray.Dataset
        TMD schedule from :func:`make_schedule` or :func:`locked_schedule`.
    fidelity : {"full", "simplified"}
        Model fidelity.
    dt : float
        Integration and output time step. [s]
    duration : float, optional
        Simulated time; defaults to the elevation record's length. [s]
    name : str
        Human-readable label used in logs (not part of :attr:`case_id`).
    """

    elevation: xr.DataArray
    schedule: xr.Dataset
    fidelity: str = "full"
    dt: float = 0.05
    duration: float | None = None
    name: str = field(default="case", compare=False)

    def __post_init__(self):
        if self.fidelity not in FIDELITIES:
            raise ValueError(
                f"fidelity must be one of {FIDELITIES}, got {self.fidelity!r}"
            )
        if not self.dt > 0:
            raise ValueError(f"dt must be positive [s], got {self.dt!r}")
        t = self.elevation["time"].values
        if t.size < 2 or t[0] != 0 or not np.allclose(np.diff(t), t[1] - t[0]):
            raise ValueError(
                "elevation must be on a uniform time coordinate starting at 0 s"
            )
        if not np.all(np.isfinite(self.elevation.values)):
            raise ValueError("elevation contains NaN or Inf")
        if self.duration is not None and self.duration > t[-1] + 1e-9:
            raise ValueError(
                f"duration {self.duration} s is longer than the elevation record ({t[-1]} s)"
            )

    @property
    def locked(self):
        """True if the TMDs are locked to the hull for the whole run (:func:`locked_schedule`)."""
        return schedule_is_locked(self.schedule)

    @property
    def tmax(self):
        """Simulated time [s]."""
        return float(
            self.duration if self.duration is not None else self.elevation.time[-1]
        )

    @property
    def case_id(self):
        """Stable hash of everything that determines the result (16 hex digits)."""
        h = hashlib.sha256()
        for arr in (
            self.elevation["time"].values,
            self.elevation.values,
            self.schedule["time"].values,
            self.schedule["stiffness"].values,
            self.schedule["damping"].values,
        ):
            h.update(np.ascontiguousarray(arr, dtype=float).tobytes())
        h.update(f"{self.fidelity}|{self.dt!r}|{self.tmax!r}".encode())
        if self.locked:
            h.update(b"|locked")
        return h.hexdigest()[:16]


# --- Case files and engine resolution (used by workflow/rules/runs.smk) -----------

#: Dimension of the schedule's switch instants in a case file (elevation: ``time``).
SCHEDULE_TIME = "schedule_time"


def case_to_dataset(case):
    """A :class:`Case` as a Dataset for ``results/cases/{case}.nc``.

    Layout: ``Wave1Elev`` [m] on ``time`` [s]; ``stiffness`` [N m-1] and ``damping``
    [N s m-1] on (``schedule_time`` [s], ``tmd``); ``locked`` (1 = TMDs locked); attrs ``fidelity``, ``dt`` [s],
    ``duration`` [s] (absent = the record length), ``case_name`` and ``case_id`` (a check
    on reading).

    Parameters
    ----------
    case : Case

    Returns
    -------
    xarray.Dataset
    """
    sched = case.schedule.rename({"time": SCHEDULE_TIME})
    ds = xr.Dataset(
        {
            "Wave1Elev": ("time", np.asarray(case.elevation.values, dtype=float)),
            "stiffness": ((SCHEDULE_TIME, "tmd"), sched["stiffness"].values),
            "damping": ((SCHEDULE_TIME, "tmd"), sched["damping"].values),
            "locked": ((), np.int8(case.locked)),
        },
        coords={
            "time": np.asarray(case.elevation["time"].values, dtype=float),
            SCHEDULE_TIME: sched[SCHEDULE_TIME].values,
            "tmd": sched["tmd"].values,
        },
    )
    ds.attrs.update(
        fidelity=case.fidelity,
        dt=float(case.dt),
        case_name=case.name,
        case_id=case.case_id,
    )
    if case.duration is not None:
        ds.attrs["duration"] = float(case.duration)
    return ds


def case_from_dataset(ds):
    """The :class:`Case` stored by :func:`case_to_dataset`.

    Raises
    ------
    ValueError
        If a variable or attribute is missing, or the stored ``case_id`` does not match the
        data (the file was edited or corrupted).
    """
    names = ("Wave1Elev", "stiffness", "damping", "locked")
    missing = [v for v in names if v not in ds.variables]
    missing += [a for a in ("fidelity", "dt") if a not in ds.attrs]
    if missing:
        raise ValueError(
            f"case dataset lacks {missing} (write it with case_to_dataset)"
        )
    if int(ds["locked"].values):
        schedule = locked_schedule()
    else:
        schedule = make_schedule(
            ds[SCHEDULE_TIME].values,
            ds["stiffness"].transpose(SCHEDULE_TIME, "tmd").sel(tmd=list(TMDS)).values,
            ds["damping"].transpose(SCHEDULE_TIME, "tmd").sel(tmd=list(TMDS)).values,
        )
    elevation = xr.DataArray(
        ds["Wave1Elev"].values,
        coords={"time": ds["time"].values},
        dims="time",
        name="Wave1Elev",
    )
    duration = ds.attrs.get("duration")
    case = Case(
        elevation,
        schedule,
        fidelity=str(ds.attrs["fidelity"]),
        dt=float(ds.attrs["dt"]),
        duration=None if duration is None else float(duration),
        name=str(ds.attrs.get("case_name", "case")),
    )
    stored = ds.attrs.get("case_id")
    if stored is not None and stored != case.case_id:
        raise ValueError(
            f"case dataset says case_id {stored!r} but its data hash to "
            f"{case.case_id!r}"
        )
    return case


def resolve_engine(name, executable=None):
    """The engine that will run: ``auto`` becomes ``openfast`` or, with a warning, ``surrogate``.

    Parameters
    ----------
    name : {"surrogate", "openfast", "auto"}
        ``engine.name`` of the config.
    executable : str, optional
        ``engine.openfast.executable`` (``None`` = ``$FOWTWIN_OPENFAST`` or ``openfast`` on
        ``PATH``).

    Returns
    -------
    str
        A key of :data:`ENGINES`.

    Raises
    ------
    KeyError
        For an unknown name.
    fowtwin.errors.EngineError
        For ``openfast`` when no executable is found.
    """
    import logging

    from fowtwin.engines.openfast_run import find_executable

    log = logging.getLogger(__name__)
    if name == "auto":
        exe = find_executable(executable)
        if exe is None:
            log.warning(
                "engine.name 'auto': no OpenFAST executable found "
                "(engine.openfast.executable = %r); using the surrogate. "
                "Set engine.name: surrogate to silence this.",
                executable,
            )
            return "surrogate"
        log.info("engine.name 'auto': using OpenFAST at %s", exe)
        return "openfast"
    if name not in ENGINES:
        raise KeyError(
            f"unknown engine {name!r}; known engines: {sorted(ENGINES)} or 'auto'"
        )
    if name == "openfast":
        from fowtwin.engines.openfast import require_executable

        require_executable(executable)
    return name


__all__ += [
    "SCHEDULE_TIME",
    "case_from_dataset",
    "case_to_dataset",
    "resolve_engine",
    "schedule_is_locked",
]
