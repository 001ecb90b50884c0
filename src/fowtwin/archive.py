"""Archive of a finished study: datasets, tables, figures, config, provenance, SHA-256 manifest.

:func:`write_archive` writes ``fowtwin-{study}-{config_sha}.tar.gz`` (see :func:`archive_name`)
holding, under one top folder of that name,

- the study's outputs under their ``results/...`` paths,
- ``config.yaml``: the resolved config (defaults filled in) the outputs were made with,
- ``provenance.yaml``: package versions, the engine(s) and version(s) recorded in the
  datasets, the git commit of the workflow, the platform and host, and the run time (when
  the outputs were written and when the archive was made),
- ``MANIFEST.sha256``: one ``<sha256>  <path>`` line per other member, in ``sha256sum``
  format (``cd`` into the extracted folder and ``sha256sum -c MANIFEST.sha256`` also works).

The tar is deterministic: members sorted, owner root, mode 0644, one timestamp for all
members, gzip header without name or time. The only varying content is the run time in
``provenance.yaml``; set ``SOURCE_DATE_EPOCH`` (reproducible-builds convention) to fix it,
and the same outputs and config then give byte-identical archives.

:func:`verify_archive` checks an archive (or its extracted folder) against its manifest and
names every missing, extra, damaged or altered file.

References
----------
.. [1] Reproducible Builds, "SOURCE_DATE_EPOCH" specification, version 1.1, 2017,
   https://reproducible-builds.org/specs/source-date-epoch/.
.. [2] "Digital Twin Model Development for Mitigating Floating Offshore Wind Turbine
   Motions Due to Wave Actions", the reference study whose outputs the archive holds.
"""

from __future__ import annotations

import gzip
import hashlib
import io
import json
import logging
import os
import platform
import subprocess
import sys
import tarfile
import zlib
from base64 import urlsafe_b64encode
from datetime import UTC, datetime
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path, PurePosixPath

import yaml

from fowtwin import __version__
from fowtwin.errors import FowtwinError
from fowtwin.io import atomic_path, config_sha256, plain

logger = logging.getLogger(__name__)

__all__ = [
    "ARCHIVED_SUFFIXES",
    "MANIFEST",
    "PACKAGES",
    "LOCK_FILE",
    "ArchiveError",
    "archive_name",
    "lock_record",
    "collect_provenance",
    "verify_archive",
    "write_archive",
]

#: Name of the manifest member (relative to the archive's top folder).
MANIFEST = "MANIFEST.sha256"

#: Distributions whose versions go into ``provenance.yaml`` (missing ones are recorded as null).
PACKAGES = (
    "snakemake",
    "snakemake-executor-plugin-slurm",
    "numpy",
    "scipy",
    "pandas",
    "xarray",
    "netCDF4",
    "h5py",
    "matplotlib",
    "deap",
    "rosco",
    "openfast-io",
    "moorpy",
    "moordyn",
    "pyyaml",
    "jsonschema",
)

_CHUNK = 1 << 20

#: The lock file of the exact package versions, at the workflow checkout's root (README,
#: "Pinned environment").
LOCK_FILE = "requirements.lock"

#: Upstream files (recorded job inputs) that go into the archive besides the targets.
ARCHIVED_SUFFIXES = (".nc", ".csv", ".md", ".png")


class ArchiveError(FowtwinError, ValueError):
    """An archive is unreadable, or its members do not match its manifest."""


def archive_name(study, config):
    """File name of a study's archive.

    Parameters
    ----------
    study : str
        Study name (config key ``study``).
    config : Mapping
        The resolved workflow config.

    Returns
    -------
    str
        ``fowtwin-{study}-{sha}.tar.gz`` with the first 12 hex digits of the config's
        SHA-256 (:func:`fowtwin.io.config_sha256`).
    """
    return f"fowtwin-{study}-{config_sha256(config)[:12]}.tar.gz"


def _sha256_file(path):
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        while chunk := fh.read(_CHUNK):
            h.update(chunk)
    return h.hexdigest()


def _utc(ts):
    return datetime.fromtimestamp(ts, UTC).strftime("%Y-%m-%dT%H:%M:%SZ")


def _now():
    """Archive time [s since epoch]: ``SOURCE_DATE_EPOCH`` if set, else the clock."""
    fixed = os.environ.get("SOURCE_DATE_EPOCH")
    if fixed is not None:
        try:
            return int(fixed)
        except ValueError:
            raise ArchiveError(
                f"SOURCE_DATE_EPOCH={fixed!r} is not an integer number of seconds"
            ) from None
    return int(datetime.now(UTC).timestamp())


def _git(repo, *args):
    try:
        proc = subprocess.run(
            ["git", "-C", str(repo), *args],
            capture_output=True,
            text=True,
            timeout=30,
            check=False,
        )
    except (OSError, subprocess.TimeoutExpired):
        return None
    return proc.stdout.strip() if proc.returncode == 0 else None


def _engines(paths):
    """Sorted unique (engine, engine_version) pairs recorded in the netCDF files."""
    import netCDF4

    found = set()
    for p in paths:
        if not str(p).endswith(".nc"):
            continue
        try:
            with netCDF4.Dataset(p) as nc:
                attrs = {k: nc.getncattr(k) for k in nc.ncattrs()}
        except OSError:
            continue
        if "engine" in attrs:
            found.add(
                (str(attrs["engine"]), str(attrs.get("engine_version", "unknown")))
            )
    return [{"engine": e, "engine_version": v} for e, v in sorted(found)]


def _configured_engine(config):
    """Configured engine name, the engine it resolves to here, and that engine's version."""
    engine = config.get("engine") or {}
    name = engine.get("name")
    out = {"configured": name, "resolved": None, "version": None}
    exe = (engine.get("openfast") or {}).get("executable")
    try:
        from fowtwin.engines import resolve_engine

        out["resolved"] = resolve_engine(name, exe)
        if out["resolved"] == "openfast":
            from fowtwin.engines.openfast_run import engine_version, find_executable

            out["version"] = engine_version(find_executable(exe))
        else:
            out["version"] = f"fowtwin {__version__} (built-in surrogate)"
    except Exception as err:  # provenance records the failure instead of failing
        out["error"] = f"{type(err).__name__}: {err}"
    return out


def _metadata_record(metadata_dir, path):
    """Snakemake's job record of an output file (JSON in ``.snakemake/metadata``), or None.

    The record path is the URL-safe base64 of the file path, split into chunks of the file
    system's name limit (Snakemake's ``persistence`` layout, record format 6).
    """
    metadata_dir = Path(metadata_dir)
    max_len = os.pathconf(metadata_dir, "PC_NAME_MAX") if os.name == "posix" else 255
    b64 = urlsafe_b64encode(str(path).encode()).decode()
    parts = [b64[i : i + max_len - 1] for i in range(0, len(b64), max_len - 1)]
    record = metadata_dir.joinpath(*["@" + p for p in parts[:-1]], parts[-1])
    try:
        return json.loads(record.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def recorded_upstream(targets, *, workdir="."):
    """The targets plus every result file their jobs read, recursively, as Snakemake recorded it.

    Snakemake stores for each output the inputs of the job that made it (and its start and
    end time) in ``.snakemake/metadata``; following these records from the targets gives the
    datasets the study's outputs were derived from in this work dir (GA checkpoints, cases,
    runs, ...), and no stale file of an earlier config.

    Parameters
    ----------
    targets : iterable of str
        Output paths relative to ``workdir`` (e.g. the inputs of ``rule all``).
    workdir : str or path-like
        The Snakemake work dir.

    Returns
    -------
    files : list of str
        The targets, then the recorded upstream files under ``results/`` whose name ends in
        one of :data:`ARCHIVED_SUFFIXES`, sorted.
    jobs : dict
        ``n_jobs`` with a record, ``first_job_start_utc``, ``last_job_end_utc`` and
        ``job_seconds`` (sum of job wall-clock times), or ``{"n_jobs": 0}``.
    """
    workdir = Path(workdir)
    meta = workdir / ".snakemake" / "metadata"
    targets = list(dict.fromkeys(str(t) for t in targets))
    seen, todo, times = set(targets), list(targets), []
    found = []
    while todo:
        path = todo.pop()
        rec = _metadata_record(meta, path) if meta.is_dir() else None
        if rec is None:
            continue
        if rec.get("starttime") and rec.get("endtime"):
            times.append((float(rec["starttime"]), float(rec["endtime"])))
        for inp in rec.get("input") or []:
            inp = str(inp)
            if inp in seen or not inp.startswith("results/"):
                continue
            seen.add(inp)
            todo.append(inp)
            if inp.endswith(ARCHIVED_SUFFIXES) and (workdir / inp).is_file():
                found.append(inp)
    jobs = {"n_jobs": len(times)}
    if times:
        jobs.update(
            {
                "first_job_start_utc": _utc(min(t[0] for t in times)),
                "last_job_end_utc": _utc(max(t[1] for t in times)),
                "job_seconds": round(sum(t[1] - t[0] for t in times), 1),
            }
        )
    return targets + sorted(set(found) - set(targets)), jobs


def lock_record(lock_path):
    """SHA-256 of a lock file and every locked package installed at another version.

    Parameters
    ----------
    lock_path : str or path-like
        A pip requirements file with ``name==version`` pins (:data:`LOCK_FILE`).

    Returns
    -------
    dict or None
        ``file`` (the name), ``sha256``, ``packages`` (number of pins) and ``differs``:
        name -> ``{"locked": ..., "installed": ...}`` (``installed`` None = missing); None
        if there is no such file.
    """
    path = Path(lock_path)
    if not path.is_file():
        return None
    pins = {}
    for line in path.read_text(encoding="utf-8").splitlines():
        head = line.split("#", 1)[0].strip().rstrip("\\").strip()
        if "==" in head and not head.startswith("-"):
            name, _, pinned = head.partition("==")
            pins[name.split("[", 1)[0].strip()] = pinned.split(";", 1)[0].strip()
    differs = {}
    for name, pinned in sorted(pins.items()):
        try:
            installed = version(name)
        except PackageNotFoundError:
            installed = None
        if installed != pinned:
            differs[name] = {"locked": pinned, "installed": installed}
    return {
        "file": path.name,
        "sha256": _sha256_file(path),
        "packages": len(pins),
        "differs": differs,
    }


def collect_provenance(paths, *, config, repo=None, jobs=None):
    """Provenance record of an archive.

    Parameters
    ----------
    paths : iterable of str or path-like
        The files being archived (engines are read from the netCDF attributes, run times
        from the modification times).
    config : Mapping
        The resolved config (its ``engine.name`` is the configured engine).
    repo : str or path-like, optional
        The workflow's git checkout (for the commit and whether it had local changes, and
        its lock file :data:`LOCK_FILE`, see :func:`lock_record`).
    jobs : Mapping, optional
        Job timing from :func:`recorded_upstream`, stored under ``run_time.jobs``.

    Returns
    -------
    dict
        ``fowtwin_version``, ``config_sha256``, ``engine`` (configured name, the engine
        it resolves to on this machine and its version, and the engines/versions recorded
        in the archived datasets), ``packages``, ``lock`` (:func:`lock_record` of the
        checkout's lock file, None without one), ``python``, ``platform``,
        ``git`` (commit, dirty) and ``run_time`` (UTC times as ISO 8601: first and last
        output written, archive created, and the recorded jobs' span and total time). With
        ``SOURCE_DATE_EPOCH`` set, every time is that value and job times are left out.
    """
    paths = [Path(p) for p in paths]
    packages = {}
    for name in PACKAGES:
        try:
            packages[name] = version(name)
        except PackageNotFoundError:
            packages[name] = None
    now = _now()
    jobs = dict(jobs or {})
    if "SOURCE_DATE_EPOCH" in os.environ or not paths:
        first = last = now
        jobs = {"n_jobs": jobs["n_jobs"]} if "n_jobs" in jobs else {}
    else:
        mtimes = [p.stat().st_mtime for p in paths]
        first, last = min(mtimes), max(mtimes)
    git = {"commit": None, "dirty": None}
    if repo is not None:
        commit = _git(repo, "rev-parse", "HEAD")
        if commit is not None:
            status = _git(repo, "status", "--porcelain", "--untracked-files=no")
            git = {"commit": commit, "dirty": bool(status)}
    return {
        "fowtwin_version": __version__,
        "config_sha256": config_sha256(config),
        "engine": {**_configured_engine(config), "used": _engines(paths)},
        "packages": packages,
        "lock": lock_record(Path(repo) / LOCK_FILE) if repo is not None else None,
        "python": sys.version.split()[0],
        "platform": {
            "system": platform.platform(),
            "machine": platform.machine(),
            "host": platform.node(),
        },
        "git": git,
        "run_time": {
            "outputs_first_written_utc": _utc(first),
            "outputs_last_written_utc": _utc(last),
            "archive_created_utc": _utc(now),
            "jobs": jobs,
        },
    }


def _arcname(name):
    p = PurePosixPath(str(name).replace(os.sep, "/"))
    if p.is_absolute() or ".." in p.parts or not p.parts:
        raise ArchiveError(f"archive member name {str(name)!r} must be a relative path")
    if str(p) == MANIFEST:
        raise ArchiveError(f"{MANIFEST!r} is reserved for the manifest")
    return str(p)


def write_archive(path, files, *, config, provenance):
    """Write a deterministic ``.tar.gz`` of the files, config, provenance and manifest.

    Parameters
    ----------
    path : str or path-like
        Output ``.tar.gz``; its name without ``.tar.gz`` is the top folder inside.
    files : Mapping
        Member name (relative path, e.g. ``results/waves/spectra.nc``) -> file on disk.
    config : Mapping
        Resolved config, stored as ``config.yaml``.
    provenance : Mapping
        Stored as ``provenance.yaml`` (see :func:`collect_provenance`); its
        ``run_time.archive_created_utc`` is the timestamp of every member.

    Returns
    -------
    pathlib.Path
        The written archive.

    Raises
    ------
    ArchiveError
        If a member name is not a relative path, is reserved, or a file is missing.
    """
    path = Path(path)
    if not path.name.endswith(".tar.gz"):
        raise ArchiveError(f"{path}: an archive name must end in .tar.gz")
    root = path.name[: -len(".tar.gz")]
    members = {}
    for name, src in files.items():
        arc = _arcname(name)
        if not Path(src).is_file():
            raise ArchiveError(f"{src}: no such file to archive (as {arc})")
        members[arc] = Path(src)
    extra = {
        "config.yaml": yaml.safe_dump(plain(config), sort_keys=True).encode(),
        "provenance.yaml": yaml.safe_dump(plain(provenance), sort_keys=True).encode(),
    }
    clash = sorted(set(extra) & set(members))
    if clash:
        raise ArchiveError(f"member name(s) {clash} are reserved for the archive")
    created = provenance.get("run_time", {}).get("archive_created_utc")
    mtime = (
        int(
            datetime.strptime(created, "%Y-%m-%dT%H:%M:%SZ")
            .replace(tzinfo=UTC)
            .timestamp()
        )
        if created
        else 0
    )
    digests = {name: hashlib.sha256(data).hexdigest() for name, data in extra.items()}
    digests.update({name: _sha256_file(src) for name, src in members.items()})
    manifest = "".join(f"{digests[n]}  {n}\n" for n in sorted(digests)).encode()

    def info(name, size):
        ti = tarfile.TarInfo(f"{root}/{name}")
        ti.size, ti.mtime, ti.mode = size, mtime, 0o644
        ti.uid = ti.gid = 0
        ti.uname = ti.gname = "root"
        return ti

    with atomic_path(path) as tmp:
        with (
            open(tmp, "wb") as raw,
            gzip.GzipFile(filename="", mode="wb", fileobj=raw, mtime=0) as gz,
            tarfile.open(fileobj=gz, mode="w", format=tarfile.GNU_FORMAT) as tar,
        ):
            for name in sorted(set(members) | set(extra)):
                if name in extra:
                    tar.addfile(info(name, len(extra[name])), io.BytesIO(extra[name]))
                else:
                    with open(members[name], "rb") as fh:
                        tar.addfile(info(name, members[name].stat().st_size), fh)
            tar.addfile(info(MANIFEST, len(manifest)), io.BytesIO(manifest))
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
    logger.info("archived %d files into %s", len(digests), path)
    return path


def _parse_manifest(text, where):
    entries = {}
    for i, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        digest, sep, name = line.partition("  ")
        if not sep or len(digest) != 64 or not name:
            raise ArchiveError(f"{where}: {MANIFEST} line {i} is malformed: {line!r}")
        entries[name] = digest
    return entries


def _hash_stream(fh):
    h = hashlib.sha256()
    while chunk := fh.read(_CHUNK):
        h.update(chunk)
    return h.hexdigest()


def _read_tar(path):
    """(root, {member: sha256}, manifest text or None, damage message or None)."""
    found, manifest, root, damage, current = {}, None, None, None, None
    try:
        with tarfile.open(path, mode="r:gz") as tar:
            for ti in tar:
                top, _, name = ti.name.partition("/")
                if root is None:
                    root = top
                if not ti.isfile():
                    continue
                if top != root or not name:
                    raise ArchiveError(
                        f"{path}: member {ti.name!r} is outside the top folder {root!r}"
                    )
                current = name
                fh = tar.extractfile(ti)
                if name == MANIFEST:
                    manifest = fh.read().decode("utf-8")
                else:
                    found[name] = _hash_stream(fh)
                current = None
    except (tarfile.TarError, zlib.error, EOFError, gzip.BadGzipFile, OSError) as err:
        where = (
            f"while reading member {current!r}"
            if current
            else f"after member {sorted(found)[-1]!r}"
            if found
            else "at its start"
        )
        damage = f"the archive is damaged {where} ({type(err).__name__}: {err})"
    return root, found, manifest, damage


def _read_dir(path):
    path = Path(path)
    if not (path / MANIFEST).is_file():
        raise ArchiveError(f"{path}: no {MANIFEST} in this folder")
    found = {}
    for p in sorted(path.rglob("*")):
        rel = p.relative_to(path).as_posix()
        if p.is_file() and rel != MANIFEST:
            found[rel] = _sha256_file(p)
    return path.name, found, (path / MANIFEST).read_text(encoding="utf-8"), None


def verify_archive(path):
    """Check an archive (or its extracted top folder) against its SHA-256 manifest.

    Parameters
    ----------
    path : str or path-like
        A ``.tar.gz`` written by :func:`write_archive`, or the folder it extracts to.

    Returns
    -------
    list of str
        The verified member names (manifest order).

    Raises
    ------
    ArchiveError
        Naming every file whose SHA-256 differs from the manifest, every file listed but
        missing, every file present but not listed, a damaged compressed stream (with the
        member being read), or a missing/malformed manifest.
    """
    path = Path(path)
    if path.is_dir():
        root, found, manifest, damage = _read_dir(path)
    elif path.is_file():
        root, found, manifest, damage = _read_tar(path)
    else:
        raise ArchiveError(f"{path}: no such archive or folder")
    problems = [damage] if damage else []
    if manifest is None:
        problems.append(
            f"no {MANIFEST} found after {len(found)} member(s): the archive is truncated "
            "or damaged, or not a fowtwin archive"
        )
        expected = {}
    else:
        expected = _parse_manifest(manifest, path)
    for name, digest in expected.items():
        if name not in found:
            if not damage:
                problems.append(f"{name}: listed in {MANIFEST} but missing")
        elif found[name] != digest:
            problems.append(
                f"{name}: SHA-256 mismatch (manifest {digest[:16]}..., "
                f"file {found[name][:16]}...): the file is corrupt or was changed"
            )
    for name in sorted(set(found) - set(expected)) if manifest is not None else []:
        problems.append(f"{name}: present but not listed in {MANIFEST}")
    if problems:
        raise ArchiveError(
            f"{path} (top folder {root!r}) failed verification, "
            f"{len(problems)} problem(s):\n  - " + "\n  - ".join(problems)
        )
    return list(expected)
