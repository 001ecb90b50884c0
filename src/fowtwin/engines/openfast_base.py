"""The OpenFAST base deck read once, and openfast_io's writer without rosco (start-up cost).

``openfast_io`` needs ``rosco.toolbox.utilities`` only to read and write the ROSCO
``DISCON.IN`` file, and that module imports all of WISDEM (5-10 s per process, most of an
OpenFAST job's overhead). So:

* the base deck is read once per work folder and kept as a pickle named by a digest of the
  deck's files, the templates and the package versions (:func:`load_base_deck`);
* each distinct DISCON file is rendered once with rosco into the same folder and copied into
  the case decks afterwards (:func:`_discon_files`);
* the writer is imported with the rosco import blocked (:func:`_writer_class`).

A job in a work folder whose cache exists then starts without rosco or WISDEM.
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib.metadata
import io
import logging
import os
import pickle
import re
import shutil
import tempfile
import threading
import types
from pathlib import Path

from fowtwin.deck import (
    base_deck_dir,
    deck_file,
    failing_file,
    openfast_io_module,
    rosco_discon_library,
)
from fowtwin.errors import DeckError

__all__ = ["STDOUT_LOCK", "load_base_deck", "write_deck_files"]

logger = logging.getLogger(__name__)

#: openfast_io prints; its output is captured with redirect_stdout, which swaps the global
#: sys.stdout, so concurrent deck writers (simulate_batch workers) take turns.
STDOUT_LOCK = threading.Lock()


def _read_base_deck(deck_dir, templates):
    """(fst_vt, StC template vt) of the base deck, read with openfast_io (imports rosco, for
    the DISCON file)."""
    fst = deck_file(deck_dir)
    reader = openfast_io_module("FAST_reader", rosco=True).InputReader_OpenFAST()
    reader.FAST_InputFile = fst.name
    reader.FAST_directory = str(fst.parent)
    reader.path2dll = str(rosco_discon_library())
    chatter = io.StringIO()
    try:
        with STDOUT_LOCK, contextlib.redirect_stdout(chatter):
            reader.execute()
            stc = reader.read_StC(str(Path(templates) / "hull_tmd_StC.dat"))
    except (OSError, ValueError, IndexError, KeyError, TypeError) as err:
        where = failing_file(err) or fst
        raise DeckError(
            f"{where}: truncated or malformed deck file, openfast_io cannot read it "
            f"({type(err).__name__}: {err}) (base deck {fst})"
        ) from err
    if chatter.getvalue().strip():
        logger.debug("openfast_io: %s", chatter.getvalue().strip())
    if "DISCON_in" not in reader.fst_vt or not reader.fst_vt["DISCON_in"]:
        raise DeckError(
            f"{fst}: the ROSCO DISCON file could not be read (is rosco installed?)"
        )
    return reader.fst_vt, stc


#: A relative path out of the deck folder inside a deck input file (``"../x/y.dat"``).
_OUTSIDE_PATH = re.compile(r"""["']?((?:\.\./)+[^\s"',]+)""")


def _deck_files(folder):
    """Every file the base deck in ``folder`` can read: the folder's own (recursively) and
    those its text input files name through ``../`` paths (the UMaineSemi deck shares its
    blade, tower and airfoil files with the sibling ``IEA-15-240-RWT`` folder)."""
    own = sorted(p for p in folder.rglob("*") if p.is_file())
    outside = set()
    for path in own:
        if path.suffix.lower() not in (".fst", ".dat", ".in", ".txt", ".yaml"):
            continue
        if path.stat().st_size > 1_000_000:
            continue
        text = path.read_text(encoding="utf-8", errors="replace")
        for ref in _OUTSIDE_PATH.findall(text):
            target = (path.parent / ref).resolve()
            if target.is_file():
                outside.add(target)
            elif target.is_dir():
                outside.update(p for p in target.rglob("*") if p.is_file())
    return own + sorted(outside)


def _deck_key(deck_dir, templates):
    """Digest of everything the read base deck depends on: its files
    (:func:`_deck_files`) and the templates by path, size and modification time, and the
    versions of openfast_io, rosco and fowtwin."""
    from fowtwin import __version__

    h = hashlib.sha256()
    folder = base_deck_dir(deck_dir)
    for path in _deck_files(folder) + sorted(
        p for p in Path(templates).iterdir() if p.is_file()
    ):
        st = path.stat()
        h.update(f"{path}|{st.st_size}|{st.st_mtime_ns}\n".encode())
    for dist in ("openfast_io", "rosco"):
        try:
            h.update(importlib.metadata.version(dist).encode())
        except importlib.metadata.PackageNotFoundError:
            h.update(b"-")
    h.update(__version__.encode())
    return h.hexdigest()[:20]


_BASE_DECKS: dict = {}
_KEYS: dict = {}


def load_base_deck(deck_dir, templates, cache_dir=None):
    """(fst_vt, StC template vt) of the base deck: read once per process, and once per
    ``cache_dir`` across processes (a pickle named by :func:`_deck_key`).

    Parameters
    ----------
    deck_dir : str, optional
        Base deck folder (``None`` = rosco's deck).
    templates : path-like
        The template folder (its ``hull_tmd_StC.dat`` is read).
    cache_dir : str or path-like, optional
        Folder of the pickled deck (created); ``None`` = no cache across processes.

    Returns
    -------
    (dict, dict)
        Never modify them; the deck writer works on a deep copy.

    Raises
    ------
    DeckError
        If the deck or the templates cannot be read.
    """
    memo = (deck_dir, str(templates))
    if memo not in _KEYS:  # the files do not change within a job
        _KEYS[memo] = _deck_key(deck_dir, templates)
    key = _KEYS[memo]
    if key in _BASE_DECKS:
        return _BASE_DECKS[key]
    path = None if cache_dir is None else Path(cache_dir) / f"base_deck_{key}.pickle"
    deck = None
    if path is not None and path.is_file():
        try:
            deck = pickle.loads(path.read_bytes())
        except (OSError, pickle.UnpicklingError, EOFError, AttributeError) as err:
            logger.warning("ignoring unreadable deck cache %s (%s)", path, err)
    if deck is None:
        vt, stc = _read_base_deck(deck_dir, templates)
        # rosco's rotor-performance objects as plain namespaces: unpickling them must not
        # import rosco (only their attributes are used, by :func:`_render_discon`)
        discon = vt["DISCON_in"]
        for key in ("Cp", "Ct", "Cq"):
            if not isinstance(discon.get(key), (types.SimpleNamespace, type(None))):
                discon[key] = types.SimpleNamespace(**vars(discon[key]))
        data = pickle.dumps((vt, stc), protocol=pickle.HIGHEST_PROTOCOL)
        deck = pickle.loads(data)  # the structure every later process gets
        if path is not None:
            _write_atomic(path, data)
    _BASE_DECKS[key] = deck
    return deck


def _write_atomic(path, data):
    """Write bytes to ``path`` through a temporary file in its folder (no reader sees a
    partial file; concurrent writers of the same content are harmless)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    with os.fdopen(fd, "wb") as fh:
        fh.write(data)
    os.replace(tmp, path)


def _writer_class():
    """``openfast_io``'s ``InputWriter_OpenFAST``, imported without ``rosco.toolbox``
    (:func:`fowtwin.deck.openfast_io_module`): fowtwin renders DISCON.IN itself
    (:class:`_CaseWriter`), so openfast_io's DISCON step is not needed."""
    return openfast_io_module("FAST_writer", rosco=False).InputWriter_OpenFAST


def _render_discon(discon, folder, root):
    """Write ``case_DISCON.IN`` and ``case_Cp_Ct_Cq.txt`` of the DISCON inputs into
    ``folder`` with rosco's writer (as openfast_io's ``write_DISCON_in`` does)."""
    from rosco.toolbox import utilities as rosco_utilities

    turbine = type("Turbine", (), {})()
    for attr, key in (
        ("v_rated", "v_rated"),
        ("Cp", "Cp"),
        ("Ct", "Ct"),
        ("Cq", "Cq"),
        ("Cp_table", "Cp_table"),
        ("Ct_table", "Ct_table"),
        ("Cq_table", "Cq_table"),
        ("pitch_initial_rad", "Cp_pitch_initial_rad"),
        ("TSR_initial", "Cp_TSR_initial"),
    ):
        setattr(turbine, attr, discon[key])
    turbine.TurbineName = "OpenFAST_IO Turbine"
    controller = type("Controller", (), {})()
    perf = discon["PerfFileName"]
    rosco_utilities.write_rotor_performance(
        turbine, txt_filename=str(Path(folder) / perf)
    )
    rosco_utilities.write_DISCON(
        turbine,
        controller,
        param_file=str(Path(folder) / f"{root}_DISCON.IN"),
        txt_filename=perf,
        rosco_vt=discon,
    )


def _discon_files(discon, cache_dir, root):
    """Folder holding the rendered DISCON files of ``discon`` (rendered once per
    distinct content into ``cache_dir``)."""
    key = hashlib.sha256(pickle.dumps(discon, protocol=4)).hexdigest()[:20]
    cache = Path(cache_dir)
    cache.mkdir(parents=True, exist_ok=True)
    folder = cache / f"discon_{key}"
    if not (folder / f"{root}_DISCON.IN").is_file():
        tmp = Path(tempfile.mkdtemp(dir=cache, prefix=".discon_"))
        with STDOUT_LOCK, contextlib.redirect_stdout(io.StringIO()):
            _render_discon(discon, tmp, root)
        try:
            os.replace(tmp, folder)
        except OSError:  # another job rendered it first
            shutil.rmtree(tmp, ignore_errors=True)
    return folder


def write_deck_files(vt, case_dir, cache_dir, root):
    """Write every input file of ``vt`` into ``case_dir`` under the root name ``root``
    (openfast_io's writer, with the DISCON files copied from :func:`_discon_files`)."""
    writer = _writer_class()()
    writer.fst_vt = vt
    writer.FAST_runDirectory = str(case_dir)
    writer.FAST_namingOut = root
    # the names openfast_io's own DISCON step sets, then the files it would write
    vt["ServoDyn"]["DLL_InFile"] = f"{root}_DISCON.IN"
    vt["DISCON_in"]["PerfFileName"] = f"{root}_Cp_Ct_Cq.txt"
    source = _discon_files(vt["DISCON_in"], cache_dir, root)
    for path in source.iterdir():
        shutil.copyfile(path, Path(case_dir) / path.name)
    writer.write_DISCON_in = lambda: None  # done above (rosco's writer is not loaded)
    chatter = io.StringIO()
    with STDOUT_LOCK, contextlib.redirect_stdout(chatter):
        writer.execute()
