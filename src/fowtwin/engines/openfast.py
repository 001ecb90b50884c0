"""The OpenFAST engine: one deck, one process and one harvest per case (DESIGN §3).

``simulate(case, **options)`` writes the case's deck into ``<work_dir>/<case_id>/`` (see
:mod:`fowtwin.engines.openfast_deck`), runs the user's ``openfast`` executable there with a
timeout (:mod:`fowtwin.engines.openfast_run`), checks the run, and returns the harvested
channels on ``time`` with fowtwin's names and units. A finished case folder carries a stamp
(``fowtwin_done.json``: case_id, the digest of every deck setting and template, the engine
version) and the harvested ``case_result.nc``; calling ``simulate`` again with the same case
and settings reuses it without running OpenFAST. A failed case keeps its partial outputs and
its log (``case.log``) for diagnosis and is rerun next time.

The engine takes one :class:`OpenFASTSettings`, built from the keys of the config section
``engine.openfast`` (except ``retries``, which the workflow uses) plus ``work_dir``,
``deck_dir``, ``tmd_mass`` and ``stc_files`` (:class:`OpenFASTEngine`).
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import fcntl
import json
import logging
import shutil
import threading
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from fowtwin.engines import CHANNELS, TMDS, Case, check_settings, constant_schedule
from fowtwin.engines.openfast_deck import (
    DECK_ROOT,
    DeckSettings,
    deck_gravity,
    output_channels,
    write_case_deck,
)
from fowtwin.engines.openfast_run import (
    ENV_EXECUTABLE,
    HarvestSpec,
    check_log,
    engine_version,
    find_executable,
    harvest,
    run_openfast,
)
from fowtwin.errors import DatasetError, EngineError
from fowtwin.io import read_dataset as _read_dataset
from fowtwin.io import write_dataset as _write_dataset

__all__ = [
    "ENV_EXECUTABLE",
    "OpenFASTEngine",
    "OpenFASTSettings",
    "config_problems",
    "engine_version",
    "find_executable",
    "require_executable",
    "simulate",
    "simulate_batch",
]

logger = logging.getLogger(__name__)

#: netCDF4/HDF5 is not thread-safe: the worker threads of :func:`simulate_batch` read and
#: write their case results one at a time (a concurrent write crashed the process).
_NETCDF_LOCK = threading.Lock()


def read_dataset(path):
    """:func:`fowtwin.io.read_dataset` (loads and closes the file) under :data:`_NETCDF_LOCK`."""
    with _NETCDF_LOCK:
        return _read_dataset(path)


def write_dataset(ds, path):
    """:func:`fowtwin.io.write_dataset` under :data:`_NETCDF_LOCK`."""
    with _NETCDF_LOCK:
        return _write_dataset(ds, path)


_STAMP = "fowtwin_done.json"
_RESULT = "case_result.nc"
_LOG = f"{DECK_ROOT}.log"
#: Files a finished case keeps when ``keep_outputs`` is False.
_KEEP_ALWAYS = {_STAMP, _RESULT, _LOG, f"{DECK_ROOT}.sum", ".lock"}


def require_executable(executable=None):
    """The OpenFAST executable, or an :class:`EngineError` that says how to provide one."""
    path = find_executable(executable)
    if path is None:
        what = (
            f"engine.openfast.executable = {executable!r} is not an executable file or command"
            if executable is not None
            else f"no 'openfast' on PATH and ${ENV_EXECUTABLE} is not set"
        )
        raise EngineError(
            f"no OpenFAST executable found ({what}); set engine.openfast.executable to the "
            "path of an openfast binary, or use engine.name: surrogate or auto"
        )
    return path


#: Settings of the run (the rest go to :class:`DeckSettings`).
_RUN_KEYS = (
    "executable",
    "timeout_s",
    "work_dir",
    "keep_outputs",
    "max_mean_heave_m",
    "workers",
)
#: Settings of the deck, as :class:`DeckSettings` fields (``full``/``simplified`` give the
#: glue-code steps ``dt_full``/``dt_simplified``).
_DECK_KEYS = (
    "full",
    "simplified",
    "second_order",
    "wind",
    "output_format",
    "wave_low_cutoff",
    "wave_high_cutoff",
    "tmd_mass",
    "stc_files",
    "deck_dir",
    "templates_dir",
    "stroke_limit",
    "stop_stiffness",
    "stop_damping",
)


#: Type of each setting that is not None (config values may be ints, lists, paths).
_TYPES = {
    "executable": str,
    "timeout_s": float,
    "work_dir": str,
    "max_mean_heave_m": float,
    "keep_outputs": bool,
    "workers": int,
    "second_order": bool,
    "wind": bool,
    "wave_low_cutoff": float,
    "wave_high_cutoff": float,
    "tmd_mass": float,
    "stc_files": lambda files: tuple(str(f) for f in files),
    "deck_dir": str,
    "templates_dir": str,
    "stroke_limit": float,
    "stop_stiffness": float,
    "stop_damping": float,
}


@dataclass(frozen=True)
class OpenFASTSettings:
    """Everything the OpenFAST engine needs besides the case.

    Build it with :meth:`from_config` from the keys of the config section
    ``engine.openfast`` (except ``retries``) plus ``work_dir``, ``deck_dir``, ``tmd_mass``
    and ``stc_files``.

    Parameters
    ----------
    deck : DeckSettings
        What determines a generated deck (time steps, second order, wind, output format,
        wave cut-offs, TMD mass and positions, deck and template folders).
    executable : str, optional
        OpenFAST executable (path or command); ``None`` = ``$FOWTWIN_OPENFAST`` or
        ``openfast`` on ``PATH``.
    timeout_s : float
        Wall-clock limit of one run. [s]
    work_dir : str
        Parent of the case folders ``<work_dir>/<case_id>/`` and of the deck cache
        ``<work_dir>/.deck_cache/``.
    keep_outputs : bool
        Keep the deck and raw output of a finished case (``False`` keeps only the stamp, the
        harvested result, the log and the summary).
    max_mean_heave_m : float
        A run whose mean heave exceeds this magnitude is rejected. [m]
    workers : int
        Concurrent OpenFAST processes of :func:`simulate_batch`.
    """

    deck: DeckSettings
    executable: str | None = None
    timeout_s: float = 7200.0
    work_dir: str = "openfast_runs"
    keep_outputs: bool = True
    max_mean_heave_m: float = 5.0
    workers: int = 1

    @classmethod
    def from_config(cls, **settings):
        """The settings from config-style keys (see the class docstring).

        Raises
        ------
        TypeError
            For an unknown key or a missing ``tmd_mass`` (listing the valid keys).
        EngineError
            For an unknown key inside ``full`` or ``simplified`` (only ``dt``).
        DeckError
            For a deck setting out of range.
        """
        check_settings("openfast", settings, _RUN_KEYS + _DECK_KEYS, ("tmd_mass",))
        typed = {
            k: v if v is None or k not in _TYPES else _TYPES[k](v)
            for k, v in settings.items()
        }
        deck = {k: v for k, v in typed.items() if k in _DECK_KEYS}
        for label in ("full", "simplified"):
            section = dict(deck.pop(label, None) or {})
            unknown = set(section) - {"dt"}
            if unknown:
                raise EngineError(
                    f"engine.openfast.{label}: unknown option(s) {sorted(unknown)}; "
                    "allowed: dt"
                )
            if "dt" in section:
                deck[f"dt_{label}"] = float(section["dt"])
        run = {k: v for k, v in typed.items() if k in _RUN_KEYS}
        run["work_dir"] = str(run.get("work_dir") or cls.work_dir)
        return cls(deck=DeckSettings(**deck), **run)

    @property
    def cache_dir(self):
        """Folder of the base-deck and DISCON caches shared by the work folder's cases."""
        return Path(self.work_dir) / ".deck_cache"


def simulate(case, settings):
    """Simulate one case with OpenFAST.

    Parameters
    ----------
    case : fowtwin.engines.Case
        The case.
    settings : OpenFASTSettings
        Engine settings.

    Returns
    -------
    xarray.Dataset
        ``CHANNELS`` (plus ``PtfmSway/Roll/Yaw`` at full fidelity) on ``time`` [s] with the
        registry's units, and the TMD forces along the TMD axes ``SStCn_Fzl``.
        ``SStCn_Fzi`` (global z) and ``SStCn_Fzl`` are OpenFAST's values in N with the TMD's
        static weight m g added back; ``SStCn_Fzl`` is then exactly the spring-damper force
        K u + C u' (the surrogate's ``SStCn_Fzi``) minus the end-stop force past the stops,
        while the global ``SStCn_Fzi`` also holds the local x reaction m (g sin(pitch) -
        a_x) projected on z. Locked TMDs (:func:`fowtwin.engines.locked_schedule`): zero
        strokes and forces. Attrs ``engine``,
        ``engine_version``, ``fidelity``, ``case_id``, ``case_name``.

    Raises
    ------
    EngineError
        If no executable is found, or the run fails any check (the message names the case,
        the reason and the log).
    DeckError
        If the deck cannot be generated (e.g. an output step that is not a whole multiple of
        the integration step).
    """
    exe = require_executable(settings.executable)
    version = engine_version(exe)
    case_id = case.case_id
    case_dir = Path(settings.work_dir) / case_id
    case_dir.mkdir(parents=True, exist_ok=True)
    stamp = {
        "case_id": case_id,
        "settings_digest": settings.deck.digest(),
        "engine_version": version,
        "max_mean_heave_m": float(settings.max_mean_heave_m),
    }
    with _locked(case_dir):
        cached = _cached_result(case_dir, stamp)
        if cached is not None:
            logger.info(
                "case %s (%s): reusing finished run in %s", case.name, case_id, case_dir
            )
            return cached
        _clear(case_dir)
        t0 = time.perf_counter()
        fst = write_case_deck(case, case_dir, settings.deck, settings.cache_dir)
        t_deck = time.perf_counter() - t0
        logger.info(
            "case %s (%s): running %s on %s (TMax %g s, %s fidelity)",
            *(case.name, case_id, exe, fst, case.tmax, case.fidelity),
        )
        result, ds, t_harvest = _run_and_harvest(case, fst, exe, settings)
        ds.attrs.update(
            engine="openfast",
            engine_version=version,
            fidelity=case.fidelity,
            case_id=case_id,
            case_name=case.name,
        )  # run times go to the stamp only: results stay bit-identical across runs
        write_dataset(ds, case_dir / _RESULT)
        stamp.update(
            wall_s=round(result.wall_s, 3),
            cpu_s=round(result.cpu_s, 3),
            deck_s=round(t_deck, 4),
            harvest_s=round(t_harvest, 4),
        )
        (case_dir / _STAMP).write_text(
            json.dumps(stamp, indent=1) + "\n", encoding="utf-8"
        )
        logger.info(
            "case %s (%s): OpenFAST %.1f s wall, deck %.2f s, harvest %.2f s",
            *(case.name, case_id, result.wall_s, t_deck, t_harvest),
        )
        if not settings.keep_outputs:
            _prune(case_dir)
        return read_dataset(case_dir / _RESULT)  # identical to what a reuse returns


def _run_and_harvest(case, fst, exe, settings):
    """Run OpenFAST on ``fst``, check it and harvest it: (RunResult, Dataset, harvest s)."""
    case_dir = fst.parent
    log_path = case_dir / _LOG
    try:
        result = run_openfast(
            fst,
            executable=exe,
            timeout_s=float(settings.timeout_s),
            log_path=log_path,
            case_id=case.case_id,
        )
        check_log(result, case_id=case.case_id)
        t0 = time.perf_counter()
        suffix = ".out" if settings.deck.output_format == "text" else ".outb"
        # OpenFAST's SStCn_Fzi includes the TMD weight carried by the preload (-m g); the
        # common schema (and the surrogate) gives the spring-damper force K u + C u'.
        # Locked TMDs have no StC load (their weight is in the ballast): nothing to add.
        weight = (
            0.0
            if case.locked
            else settings.deck.tmd_mass
            * deck_gravity(
                settings.deck.deck_dir, settings.deck.templates_dir, settings.cache_dir
            )
        )
        ds = harvest(
            case_dir / f"{DECK_ROOT}{suffix}",
            HarvestSpec(
                channels=output_channels(case.fidelity),
                tmax=case.tmax,
                dt_out=case.dt,
                offsets={f"SStC{n}_F{a}": weight for n in TMDS for a in ("zi", "zl")},
                max_mean_heave_m=float(settings.max_mean_heave_m),
            ),
            case_id=case.case_id,
            log_path=log_path,
        )
    except EngineError:
        _log_tail(log_path)
        raise
    return result, ds, time.perf_counter() - t0


def simulate_batch(cases, settings):
    """Simulate several cases, one OpenFAST process each, ``settings.workers`` at a time.

    Parameters
    ----------
    cases : sequence of fowtwin.engines.Case
        The cases.
    settings : OpenFASTSettings
        Engine settings.

    Returns
    -------
    list of xarray.Dataset
        In the order of ``cases``.

    Raises
    ------
    EngineError
        After every case has been tried, if any failed (listing each failure).
    """
    cases = list(cases)
    if settings.workers < 1:
        raise ValueError(f"workers must be >= 1, got {settings.workers!r}")
    with concurrent.futures.ThreadPoolExecutor(max_workers=settings.workers) as pool:
        futures = [pool.submit(simulate, c, settings) for c in cases]
        concurrent.futures.wait(futures)
    errors = [f.exception() for f in futures if f.exception() is not None]
    for err in errors:
        if not isinstance(err, EngineError):
            raise err
    if errors:
        raise EngineError(
            f"{len(errors)} of {len(cases)} OpenFAST case(s) failed:\n  - "
            + "\n  - ".join(str(e) for e in errors)
        )
    return [f.result() for f in futures]


class OpenFASTEngine:
    """OpenFAST behind the common engine interface (:func:`fowtwin.engines.get_engine`).

    Parameters
    ----------
    **settings
        Config-style keys of :meth:`OpenFASTSettings.from_config` (``tmd_mass`` required).

    Raises
    ------
    TypeError
        For an unknown or missing setting (the message lists the valid ones).
    """

    name = "openfast"

    def __init__(self, **settings):
        self.settings = OpenFASTSettings.from_config(**settings)

    @property
    def version(self):
        """``openfast -v`` of the executable."""
        return engine_version(require_executable(self.settings.executable))

    def simulate(self, case):
        """One case (see :func:`simulate`)."""
        return simulate(case, self.settings)

    def simulate_batch(self, cases):
        """Several cases (see :func:`simulate_batch`)."""
        return simulate_batch(cases, self.settings)

    def simulate_constant(
        self,
        elevation,
        stiffness,
        damping,
        *,
        dt,
        fidelity,
        channels=None,
        name="constant",
    ):
        """P constant K/C sets on one record: one case each, from rest.

        Returns
        -------
        xarray.Dataset
            The channels (default all :data:`~fowtwin.engines.CHANNELS`) on (``case``,
            ``time``).
        """
        cases = [
            Case(
                elevation=elevation,
                schedule=constant_schedule(k, c),
                fidelity=fidelity,
                dt=dt,
                name="constant",
            )
            for k, c in zip(
                np.atleast_2d(stiffness), np.atleast_2d(damping), strict=True
            )
        ]
        names = list(CHANNELS if channels is None else channels)
        return xr.concat([r[names] for r in self.simulate_batch(cases)], dim="case")


def config_problems(config):
    """Config check (``fowtwin.config.CHECKS``): ``engine.name: openfast`` needs an executable.

    Yields
    ------
    str
        A message naming the key, the value and what is allowed.
    """
    engine = config.get("engine", {})
    if engine.get("name") != "openfast":
        return
    executable = engine.get("openfast", {}).get("executable")
    if find_executable(executable) is None:
        where = (
            f"engine.openfast.executable = {executable!r} is not an executable file or command"
            if executable is not None
            else f"engine.openfast.executable is null, no 'openfast' on PATH and "
            f"${ENV_EXECUTABLE} is not set"
        )
        yield (
            f"config key 'engine.name': bad value 'openfast': no OpenFAST executable found "
            f"({where}); allowed: set engine.openfast.executable to an openfast binary, or "
            "engine.name: surrogate or auto"
        )


# --- case folders ----------------------------------------------------------------------------


def _log_tail(log_path, lines=15):
    """Copy the end of OpenFAST's own log into fowtwin's log (the Snakemake rule's log)."""
    try:
        text = Path(log_path).read_text(encoding="utf-8", errors="replace")
    except OSError:
        return
    tail = [ln.rstrip() for ln in text.splitlines() if ln.strip()][-lines:]
    logger.error("last lines of %s:\n%s", log_path, "\n".join(tail))


@contextlib.contextmanager
def _locked(case_dir):
    with open(case_dir / ".lock", "w") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def _cached_result(case_dir, stamp):
    path = case_dir / _STAMP
    if not path.is_file():
        return None
    try:
        old = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError):
        return None
    if not isinstance(old, Mapping) or any(old.get(k) != v for k, v in stamp.items()):
        logger.info("case folder %s was made with other settings; rerunning", case_dir)
        return None
    try:
        return read_dataset(case_dir / _RESULT)
    except DatasetError:
        return None


def _clear(case_dir):
    for entry in case_dir.iterdir():
        if entry.name == ".lock":
            continue
        if entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry)
        else:
            entry.unlink()


def _prune(case_dir):
    for entry in case_dir.iterdir():
        if entry.name in _KEEP_ALWAYS:
            continue
        if entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry)
        else:
            entry.unlink()
