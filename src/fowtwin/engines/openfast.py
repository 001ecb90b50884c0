"""The OpenFAST engine: one deck, one process and one harvest per case (DESIGN §3).

``simulate(case, **options)`` writes the case's deck into ``<work_dir>/<case_id>/`` (see
:mod:`fowtwin.engines.openfast_deck`), runs the user's ``openfast`` executable there with a
timeout (:mod:`fowtwin.engines.openfast_run`), checks the run, and returns the harvested
channels on ``time`` with fowtwin's names and units. A finished case folder carries a stamp
(``fowtwin_done.json``: case_id, the digest of every deck setting and template, the engine
version) and the harvested ``case_result.nc``; calling ``simulate`` again with the same case
and settings reuses it without running OpenFAST. A failed case keeps its partial outputs and
its log (``case.log``) for diagnosis and is rerun next time.

The keyword options are the keys of the config section ``engine.openfast`` (except
``retries``, which the workflow uses), plus ``work_dir``, ``deck_dir`` and ``tmd_mass``.
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import fcntl
import json
import logging
import shutil
import time
from collections.abc import Mapping
from pathlib import Path

from fowtwin.engines import TMDS
from fowtwin.engines.openfast_deck import (
    DECK_ROOT,
    DeckSettings,
    deck_gravity,
    output_channels,
    write_case_deck,
)
from fowtwin.engines.openfast_run import (
    ENV_EXECUTABLE,
    check_log,
    engine_version,
    find_executable,
    harvest,
    run_openfast,
)
from fowtwin.errors import DatasetError, EngineError
from fowtwin.io import read_dataset, write_dataset

__all__ = [
    "ENV_EXECUTABLE",
    "config_problems",
    "engine_version",
    "find_executable",
    "require_executable",
    "simulate",
    "simulate_batch",
]

logger = logging.getLogger(__name__)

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


def _settings(full, simplified, **kwargs):
    full = dict(full or {})
    simplified = dict(simplified or {})
    for label, section in (("full", full), ("simplified", simplified)):
        unknown = set(section) - {"dt"}
        if unknown:
            raise EngineError(
                f"engine.openfast.{label}: unknown option(s) {sorted(unknown)}; allowed: dt"
            )
    extra = {}
    if "dt" in full:
        extra["dt_full"] = float(full["dt"])
    if "dt" in simplified:
        extra["dt_simplified"] = float(simplified["dt"])
    return DeckSettings(**extra, **kwargs)


def simulate(
    case,
    *,
    executable=None,
    timeout_s=7200.0,
    work_dir="openfast_runs",
    full=None,
    simplified=None,
    second_order=True,
    wind=False,
    output_format="binary",
    wave_low_cutoff=0.0,
    wave_high_cutoff=None,
    keep_outputs=True,
    max_mean_heave_m=5.0,
    deck_dir=None,
    tmd_mass=686000.0,
    stc_files=None,
    templates_dir=None,
):
    """Simulate one case with OpenFAST.

    Parameters
    ----------
    case : fowtwin.engines.Case
        The case.
    executable : str or path-like, optional
        OpenFAST executable (path or command); ``None`` = ``$FOWTWIN_OPENFAST`` or
        ``openfast`` on ``PATH``.
    timeout_s : float
        Wall-clock limit of one run. [s]
    work_dir : str or path-like
        Parent of the case folders ``<work_dir>/<case_id>/``.
    full, simplified : dict, optional
        Fidelity settings, ``{"dt": glue-code step [s]}`` (defaults 0.025 and 0.05 s).
    second_order : bool
        Keep HydroDyn's second-order difference-frequency loads (full QTF).
    wind : bool
        Keep the base deck's aerodynamics and steady wind; ``False`` = waves only.
    output_format : {"binary", "compressed", "text"}
        OpenFAST output file (lossless float64 ``.outb``, 16-bit ``.outb``, text ``.out``).
    wave_low_cutoff : float
        SeaState ``WvLowCOff`` applied to the supplied elevation. [rad s-1]
    wave_high_cutoff : float, optional
        SeaState ``WvHiCOff``; ``None`` = Nyquist, pi/WaveDT. [rad s-1]
    keep_outputs : bool
        Keep the deck and raw output of a finished case (``False`` keeps only the stamp, the
        harvested result, the log and the summary).
    max_mean_heave_m : float
        A run whose mean heave exceeds this magnitude is rejected. [m]
    deck_dir : str, optional
        Base deck folder (``engine.deck_dir``); ``None`` = rosco's deck.
    tmd_mass : float
        Mass of each hull TMD (``tmd.mass``). [kg]
    stc_files : list of str, optional
        StC files giving the TMD positions (``tmd.stc_files``); ``None`` = the deck's
        ``StC-Force-Col{1,2,3}.dat``, as the surrogate uses.
    templates_dir : str, optional
        Folder of the deck fragments; ``None`` = the repository's ``openfast_templates/``.

    Returns
    -------
    xarray.Dataset
        ``CHANNELS`` (plus ``PtfmSway/Roll/Yaw`` at full fidelity) on ``time`` [s] with the
        registry's units, and the TMD forces along the TMD axes ``SStCn_Fzl``.
        ``SStCn_Fzi`` (global z) and ``SStCn_Fzl`` are OpenFAST's values in N with the TMD's
        static weight m g added back; ``SStCn_Fzl`` is then exactly the spring-damper force
        K u + C u' (the surrogate's ``SStCn_Fzi``), while the global ``SStCn_Fzi`` also holds
        the local x reaction m (g sin(pitch) - a_x) projected on z. Attrs ``engine``, ``engine_version``, ``fidelity``, ``case_id``,
        ``case_name``.

    Raises
    ------
    EngineError
        If no executable is found, or the run fails any check (the message names the case,
        the reason and the log).
    DeckError
        If the deck cannot be generated (e.g. an output step that is not a whole multiple of
        the integration step).
    """
    exe = require_executable(executable)
    version = engine_version(exe)
    settings = _settings(
        full,
        simplified,
        second_order=bool(second_order),
        wind=bool(wind),
        output_format=output_format,
        wave_low_cutoff=float(wave_low_cutoff),
        wave_high_cutoff=None if wave_high_cutoff is None else float(wave_high_cutoff),
        tmd_mass=float(tmd_mass),
        stc_files=None if stc_files is None else tuple(str(f) for f in stc_files),
        deck_dir=None if deck_dir is None else str(deck_dir),
        templates_dir=None if templates_dir is None else str(templates_dir),
    )
    case_id = case.case_id
    case_dir = Path(work_dir) / case_id
    case_dir.mkdir(parents=True, exist_ok=True)
    stamp = {
        "case_id": case_id,
        "settings_digest": settings.digest(),
        "engine_version": version,
        "max_mean_heave_m": float(max_mean_heave_m),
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
        fst = write_case_deck(case, case_dir, settings)
        t_deck = time.perf_counter() - t0
        log_path = case_dir / _LOG
        logger.info(
            "case %s (%s): running %s on %s (TMax %g s, %s fidelity)",
            case.name,
            case_id,
            exe,
            fst,
            case.tmax,
            case.fidelity,
        )
        try:
            result = run_openfast(
                fst,
                executable=exe,
                timeout_s=float(timeout_s),
                log_path=log_path,
                case_id=case_id,
            )
            check_log(result, case_id=case_id)
            t0 = time.perf_counter()
            suffix = ".out" if settings.output_format == "text" else ".outb"
            # OpenFAST's SStCn_Fzi includes the TMD weight carried by the preload (-m g); the
            # common schema (and the surrogate) gives the spring-damper force K u + C u'
            weight = settings.tmd_mass * deck_gravity(settings)
            ds = harvest(
                case_dir / f"{DECK_ROOT}{suffix}",
                channels=output_channels(case.fidelity),
                tmax=case.tmax,
                dt_out=case.dt,
                offsets={f"SStC{n}_F{a}": weight for n in TMDS for a in ("zi", "zl")},
                max_mean_heave_m=float(max_mean_heave_m),
                case_id=case_id,
                log_path=log_path,
            )
        except EngineError:
            _log_tail(log_path)
            raise
        t_harvest = time.perf_counter() - t0
        ds.attrs.update(
            engine="openfast",
            engine_version=version,
            fidelity=case.fidelity,
            case_id=case_id,
            case_name=case.name,
        )
        write_dataset(ds, case_dir / _RESULT)
        stamp.update(
            wall_s=round(result.wall_s, 3),
            deck_s=round(t_deck, 4),
            harvest_s=round(t_harvest, 4),
        )
        (case_dir / _STAMP).write_text(
            json.dumps(stamp, indent=1) + "\n", encoding="utf-8"
        )
        logger.info(
            "case %s (%s): OpenFAST %.1f s wall, deck %.2f s, harvest %.2f s",
            case.name,
            case_id,
            result.wall_s,
            t_deck,
            t_harvest,
        )
        if not keep_outputs:
            _prune(case_dir)
        return read_dataset(case_dir / _RESULT)  # identical to what a reuse returns


def simulate_batch(cases, *, workers=1, **options):
    """Simulate several cases, one OpenFAST process each, ``workers`` at a time.

    Parameters
    ----------
    cases : sequence of fowtwin.engines.Case
        The cases.
    workers : int
        Concurrent OpenFAST processes (each uses one core).
    **options
        Options of :func:`simulate` (unknown names raise ``TypeError``).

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
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers!r}")
    with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(simulate, c, **options) for c in cases]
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
