"""Run one OpenFAST case, decide whether it succeeded, and harvest its output by channel name.

A run succeeds only if every check of the openfast-interface note §7 passes: exit code 0, the
log says "terminated normally" and has no "Aborting"/"FATAL ERROR", the output file is
readable, its last time is TMax (within DT_Out/2) with the expected number of rows, every
requested channel is present with a known unit (no "INVALID"), no value is NaN or Inf, and
the mean heave is physically sane. Anything else raises :class:`~fowtwin.errors.EngineError`
naming the case, the reason and the case's log; the partial outputs stay in the case folder.
"""

from __future__ import annotations

import functools
import logging
import math
import os
import re
import shutil
import signal
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from fowtwin.errors import EngineError
from fowtwin.io import variable_attrs

__all__ = [
    "ENV_EXECUTABLE",
    "HarvestSpec",
    "RunResult",
    "engine_version",
    "find_executable",
    "harvest",
    "read_output",
    "run_openfast",
]

logger = logging.getLogger(__name__)

#: Environment variable that names an OpenFAST executable when the config gives none.
ENV_EXECUTABLE = "FOWTWIN_OPENFAST"

#: (OpenFAST unit, fowtwin registry unit) -> factor that converts the former to the latter.
UNIT_FACTORS = {
    ("m", "m"): 1.0,
    ("m/s", "m s-1"): 1.0,
    ("deg", "degree"): 1.0,
    ("deg/s", "degree s-1"): 1.0,
    ("kN", "N"): 1.0e3,
    ("N", "N"): 1.0,
    ("kN-m", "kN m"): 1.0,
    ("N-m", "kN m"): 1.0e-3,
    ("N-m", "N m"): 1.0,
}

_SUCCESS = "terminated normally"
_FAILURE_MARKS = ("Aborting OpenFAST", "FATAL ERROR")


def find_executable(executable=None):
    """Locate an OpenFAST executable.

    Parameters
    ----------
    executable : str or path-like, optional
        A path, or a command name looked up on ``PATH``. ``None`` means the environment
        variable ``FOWTWIN_OPENFAST`` if set, else ``openfast`` on ``PATH``.

    Returns
    -------
    pathlib.Path or None
        Absolute path of an executable file, or ``None`` if none is found.
    """
    if executable is None:
        executable = os.environ.get(ENV_EXECUTABLE) or "openfast"
    executable = str(executable)
    if os.sep in executable or (os.altsep and os.altsep in executable):
        path = Path(executable).expanduser()
        if path.is_file() and os.access(path, os.X_OK):
            return path.resolve()
        return None
    found = shutil.which(executable)
    return Path(found).resolve() if found else None


@functools.cache
def _version(path, mtime_ns):
    try:
        proc = subprocess.run(
            [str(path), "-v"], capture_output=True, text=True, timeout=60, check=False
        )
    except (OSError, subprocess.TimeoutExpired) as err:
        raise EngineError(f"cannot run '{path} -v': {err}") from err
    text = (proc.stdout or "") + (proc.stderr or "")
    tag = re.search(r"\bOpenFAST-\S+", text)
    if tag is None:
        lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
        return " | ".join(lines[:3]) or "unknown"
    extra = [
        m.group(1).strip()
        for key in ("Compiler", "Precision")
        if (m := re.search(rf"{key}:\s*(.+)", text))
    ]
    return tag.group(0) + (f" ({', '.join(extra)})" if extra else "")


def engine_version(executable):
    """The version ``openfast -v`` prints, e.g. ``OpenFAST-v5.0.0 (GCC version 12.2.0, double)``.

    Parameters
    ----------
    executable : str or path-like
        Path of the executable.

    Returns
    -------
    str
    """
    path = Path(executable)
    return _version(str(path), path.stat().st_mtime_ns)


@dataclass(frozen=True)
class RunResult:
    """What one OpenFAST process did.

    Attributes
    ----------
    returncode : int
        Exit status (negative: killed by that signal).
    wall_s : float
        Wall-clock time of the process. [s]
    log_path : pathlib.Path
        File that holds its stdout and stderr.
    cpu_s : float
        CPU time (user + system) of the process. [s]
    """

    returncode: int
    wall_s: float
    log_path: Path
    cpu_s: float = float("nan")


def run_openfast(fst, *, executable, timeout_s, log_path, case_id=None):
    """Run ``executable fst`` in the folder of ``fst``, without a shell.

    Parameters
    ----------
    fst : str or path-like
        The case's ``.fst`` file; the process runs in its folder.
    executable : str or path-like
        OpenFAST executable.
    timeout_s : float
        Wall-clock limit; the process group is killed when it is exceeded. [s]
    log_path : str or path-like
        File receiving stdout and stderr (overwritten).
    case_id : str, optional
        Named in errors.

    Returns
    -------
    RunResult

    Raises
    ------
    EngineError
        If the process cannot start or exceeds ``timeout_s``.
    """
    fst = Path(fst)
    log_path = Path(log_path)
    start = time.perf_counter()
    with open(log_path, "w", encoding="utf-8", errors="replace") as log:
        try:
            proc = subprocess.Popen(
                [str(executable), fst.name],
                cwd=fst.parent,
                stdin=subprocess.DEVNULL,
                stdout=log,
                stderr=subprocess.STDOUT,
                start_new_session=True,
            )
        except OSError as err:
            raise EngineError(
                f"cannot start OpenFAST {executable}: {err}",
                case_id=case_id,
                log_path=log_path,
            ) from err
        returncode, cpu_s = _wait_with_usage(proc, start + timeout_s)
        if returncode is None:
            _kill_group(proc)
            raise EngineError(
                f"OpenFAST did not finish within the timeout of {timeout_s} s and was killed "
                "(engine.openfast.timeout_s)",
                case_id=case_id,
                log_path=log_path,
            )
    return RunResult(returncode, time.perf_counter() - start, log_path, cpu_s)


def _wait_with_usage(proc, deadline, poll_s=0.2):
    """(exit status, CPU seconds) of ``proc``, or (None, nan) at ``deadline`` (perf_counter).

    ``os.wait4`` reaps the process with its own resource usage (not that of other children
    of this process, which may run in parallel).
    """
    while True:
        pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
        if pid == proc.pid:
            proc.returncode = os.waitstatus_to_exitcode(status)
            return proc.returncode, usage.ru_utime + usage.ru_stime
        if time.perf_counter() >= deadline:
            return None, float("nan")
        time.sleep(poll_s)


def _kill_group(proc):
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.wait()


def check_log(result, *, case_id=None):
    """Raise unless the process exited 0 and its log reports a normal end.

    Raises
    ------
    EngineError
        On a signal, a non-zero exit status, an abort message, or a missing
        "terminated normally" line; the message quotes OpenFAST's last error line.
    """
    text = result.log_path.read_text(encoding="utf-8", errors="replace")
    reason = None
    if result.returncode < 0:
        reason = f"OpenFAST was killed by signal {-result.returncode} (crash)"
    elif result.returncode != 0:
        reason = f"OpenFAST exited with status {result.returncode}"
    elif any(mark in text for mark in _FAILURE_MARKS):
        reason = "OpenFAST reported a fatal error although it exited with status 0"
    elif _SUCCESS not in text:
        reason = f"OpenFAST's output does not say '{_SUCCESS}'"
    if reason is not None:
        detail = _last_error(text)
        raise EngineError(
            reason + (f": {detail}" if detail else ""),
            case_id=case_id,
            log_path=result.log_path,
        )


def _last_error(text):
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    for i in range(len(lines) - 1, -1, -1):
        if lines[i].startswith("Aborting"):
            # the message block sits above "Simulation error level" / "Aborting"
            msgs = [ln for ln in lines[max(0, i - 6) : i] if "error level" not in ln]
            return " ".join(msgs[-3:])
    return lines[-1][:300] if lines else ""


def read_output(path):
    """Read an OpenFAST ``.outb`` or ``.out`` file with ``openfast_io``.

    Parameters
    ----------
    path : str or path-like
        Output file.

    Returns
    -------
    names : list of str
        Channel names, ``Time`` first.
    units : list of str
        Units without parentheses.
    data : numpy.ndarray, shape (n_time, n_channels)

    Raises
    ------
    EngineError
        If the file is missing, truncated or malformed.
    """
    from openfast_io.FAST_output_reader import load_ascii_output, load_binary_output

    path = Path(path)
    if not path.is_file():
        raise EngineError(f"OpenFAST wrote no output file {path.name}")
    try:
        if path.suffix == ".outb":
            data, info, _ = load_binary_output(str(path))
        else:
            data, info = load_ascii_output(str(path))
    # openfast_io raises bare Exception (short binary data), struct.error, ValueError
    # (ragged or non-numeric text rows) and IndexError (short header); all mean "malformed".
    except Exception as err:  # noqa: BLE001
        raise EngineError(
            f"OpenFAST output {path.name} is truncated or malformed "
            f"({type(err).__name__}: {err})"
        ) from err
    names = list(info["attribute_names"])
    units = list(info["attribute_units"])
    data = np.asarray(data, dtype=float)
    if data.ndim != 2 or data.shape[1] != len(names) or len(units) != len(names):
        raise EngineError(
            f"OpenFAST output {path.name} is malformed: {len(names)} names, {len(units)} "
            f"units, data of shape {data.shape}"
        )
    return names, units, data


@dataclass(frozen=True)
class HarvestSpec:
    """What a finished run must contain.

    Attributes
    ----------
    channels : tuple of str
        OpenFAST channel names to harvest (each must be in the variable registry).
    tmax : float
        Simulated time the run had to reach. [s]
    dt_out : float
        Output step. [s]
    offsets : dict, optional
        Constant added to a channel after unit conversion, in the registry's unit (the
        engine removes the TMDs' static weight from ``SStCn_Fzi`` this way).
    max_mean_heave_m : float
        Largest plausible magnitude of the mean ``PtfmHeave``. [m]
    """

    channels: tuple
    tmax: float
    dt_out: float
    offsets: dict | None = None
    max_mean_heave_m: float = 5.0


def harvest(path, spec, *, case_id=None, log_path=None):
    """Harvest requested channels from an OpenFAST output file into fowtwin's schema.

    Parameters
    ----------
    path : str or path-like
        ``.outb`` or ``.out`` file.
    spec : HarvestSpec
        Channels, expected length and plausibility limits.
    case_id, log_path : str, optional
        Named in errors.

    Returns
    -------
    xarray.Dataset
        One variable per channel on coordinate ``time`` [s], in the registry's units
        (e.g. ``TwrBsMyt`` kN-m -> "kN m", ``PtfmPitch`` deg -> "degree", ``SStC1_Fzi``
        kN -> N).

    Raises
    ------
    EngineError
        If the file is unreadable, stops before TMax or has the wrong number of rows, lacks a
        channel, has an INVALID or unknown unit, holds NaN/Inf, or the mean heave exceeds
        ``spec.max_mean_heave_m``.
    """

    def fail(reason):
        return EngineError(reason, case_id=case_id, log_path=log_path)

    try:
        names, units, data = read_output(path)
    except EngineError as err:
        raise fail(str(err)) from err
    if not names or names[0] != "Time":
        raise fail(f"{Path(path).name}: first column is {names[:1]}, not Time")
    time_s = data[:, 0]
    reason = _time_problem(time_s, spec)
    if reason:
        raise fail(reason)
    index = {n: i for i, n in enumerate(names)}
    upper = {n.upper(): i for i, n in enumerate(names)}
    channels = list(spec.channels)
    missing = [c for c in channels if c not in index and c.upper() not in upper]
    if missing:
        raise fail(f"output lacks channel(s) {missing}; it has {names[1:]}")
    out = {}
    for name in channels:
        i = index.get(name, upper.get(name.upper()))
        values, reason = _convert(name, units[i], data[:, i], spec.offsets)
        if reason:
            raise fail(reason)
        out[name] = values
    reason = _plausibility_problem(out, time_s, spec)
    if reason:
        raise fail(reason)
    grid = np.arange(time_s.size) * spec.dt_out
    return xr.Dataset(out, coords={"time": ("time", grid, {"units": "s"})})


def _time_problem(time_s, spec):
    """Why the output's times do not cover the run, or None."""
    n_expected = math.ceil(spec.tmax / spec.dt_out - 1e-6) + 1
    if time_s.size == 0 or abs(time_s[-1] - spec.tmax) > spec.dt_out / 2:
        last = time_s[-1] if time_s.size else float("nan")
        return f"output ends at t = {last:g} s, not TMax = {spec.tmax:g} s (run incomplete)"
    if time_s.size != n_expected:
        return f"output has {time_s.size} rows, expected {n_expected} (TMax/DT_Out + 1)"
    return None


def _plausibility_problem(out, time_s, spec):
    """Why the harvested channels are implausible (sinking platform, times off the
    DT_Out grid), or None."""
    if "PtfmHeave" in out:
        mean_heave = float(np.mean(out["PtfmHeave"].values))
        if abs(mean_heave) > spec.max_mean_heave_m:
            return (
                f"mean PtfmHeave is {mean_heave:.3g} m, beyond +-{spec.max_mean_heave_m} m "
                "(platform lost its support; engine.openfast.max_mean_heave_m)"
            )
    grid = np.arange(time_s.size) * spec.dt_out
    if np.max(np.abs(grid - time_s)) > spec.dt_out / 2:
        return "output times are not on the DT_Out grid"
    return None


def _convert(name, unit, column, offsets):
    """(channel in the registry's unit as an xarray.Variable, None) or (None, reason)."""
    if unit.upper() == "INVALID":
        return None, f"channel {name} has unit INVALID (OpenFAST did not compute it)"
    target = variable_attrs(name)["units"]
    factor = UNIT_FACTORS.get((unit, target))
    if factor is None:
        return (
            None,
            f"channel {name}: cannot convert OpenFAST unit {unit!r} to {target!r}",
        )
    values = column * factor + (offsets or {}).get(name, 0.0)
    if not np.all(np.isfinite(values)):
        bad = int(np.sum(~np.isfinite(values)))
        return None, f"channel {name} has {bad} NaN/Inf value(s)"
    return xr.Variable("time", values, attrs={"units": target}), None
