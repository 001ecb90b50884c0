"""Locate, check and read the OpenFAST base deck (the IEA-15-240-RWT-UMaineSemi deck of
``rosco``).

Locating: :func:`base_deck_dir`, :func:`deck_file`, :func:`rosco_discon_library`. Reading:
:func:`read_deck` (the parts the surrogate's model builder needs) and the one reader of StC
input files, :func:`read_stc_values`, behind the hull TMD positions
(:func:`read_stc_positions`, used by the model builder and the OpenFAST deck writer alike)
and the TMDs' end-stop positions (:func:`stc_stop_positions`, the default stroke limit).

The deck and ROSCO's controller library are found through the ``rosco`` distribution's
metadata (its list of installed files), without importing rosco: importing its toolbox
imports all of WISDEM, seconds per process. Look-ups are cached per process. For the same
reason openfast_io's reader and writer are imported without rosco's toolbox wherever the
ROSCO DISCON file is not needed (:func:`openfast_io_module`).

References
----------
.. [1] E. Gaertner et al., "Definition of the IEA 15-Megawatt Offshore Reference Wind
   Turbine", NREL/TP-5000-75698, 2020.
.. [2] C. Allen et al., "Definition of the UMaine VolturnUS-S Reference Platform Developed for
   the IEA Wind 15-Megawatt Offshore Reference Wind Turbine", NREL/TP-5000-76773, 2020.
"""

from __future__ import annotations

import functools
import importlib
import importlib.metadata
import sys
from pathlib import Path

import numpy as np

from fowtwin.errors import DeckError

__all__ = [
    "ROSCO_DECK",
    "base_deck_dir",
    "deck_file",
    "failing_file",
    "rosco_discon_library",
    "DEFAULT_STC_FILES",
    "default_stc_files",
    "STC_TEMPLATE",
    "read_deck",
    "read_stc_positions",
    "read_stc_values",
    "stc_stop_positions",
]

#: Path of the base deck inside the ``rosco`` distribution.
ROSCO_DECK = "Examples/Test_Cases/IEA-15-240-RWT/IEA-15-240-RWT-UMaineSemi"

#: Root name of the deck's files (``<root>.fst``, ``<root>_ElastoDyn.dat``, ...).
DECK_ROOT = "IEA-15-240-RWT-UMaineSemi"


@functools.cache
def _rosco_file(relpath):
    """A file of the installed ``rosco`` distribution, found through its metadata (rosco's
    ``__init__`` is never run: importing rosco's toolbox would import WISDEM)."""
    try:
        dist = importlib.metadata.distribution("rosco")
    except importlib.metadata.PackageNotFoundError as err:
        raise DeckError(
            "the 'rosco' package is not installed; it supplies the base deck "
            "(pip install rosco) — or set engine.deck_dir to a deck folder"
        ) from err
    for f in dist.files or ():
        if str(f).replace("\\", "/") == relpath:
            return Path(dist.locate_file(f))
    raise DeckError(f"the installed rosco package has no file {relpath!r}")


def base_deck_dir(deck_dir=None):
    """Folder of the base OpenFAST deck.

    Parameters
    ----------
    deck_dir : str or path-like, optional
        A deck folder named in the config. ``None`` means the deck shipped by ``rosco``,
        located through the package metadata (never a hard-coded site-packages path).

    Returns
    -------
    pathlib.Path
        Absolute folder holding exactly one ``*.fst`` file.

    Raises
    ------
    DeckError
        If the folder does not exist, cannot be read or holds no single ``.fst`` file.
    """
    if deck_dir is None:
        folder = _rosco_file(f"{ROSCO_DECK}/{DECK_ROOT}.fst").parent
    else:
        folder = Path(deck_dir).expanduser()
    if not folder.is_dir():
        raise DeckError(
            f"base deck folder {str(folder)!r} does not exist or is not a folder"
        )
    try:
        fst = sorted(folder.glob("*.fst"))
    except PermissionError as err:
        raise DeckError(
            f"base deck folder {str(folder)!r} cannot be read: {err}"
        ) from err
    if len(fst) != 1:
        raise DeckError(
            f"base deck folder {str(folder)!r} must hold exactly one .fst file, found "
            f"{[p.name for p in fst] or 'none'}"
        )
    return folder.resolve()


def deck_file(deck_dir=None):
    """The ``.fst`` file of the base deck (see :func:`base_deck_dir`)."""
    folder = base_deck_dir(deck_dir)
    return next(folder.glob("*.fst"))


@functools.cache
def rosco_discon_library():
    """Path of ROSCO's controller library ``libdiscon.so`` shipped by the ``rosco`` package.

    Raises
    ------
    DeckError
        If rosco is missing or ships no ``libdiscon`` library.
    """
    try:
        dist = importlib.metadata.distribution("rosco")
    except importlib.metadata.PackageNotFoundError as err:
        raise DeckError(
            "the 'rosco' package is not installed (pip install rosco)"
        ) from err
    for f in dist.files or ():
        name = Path(str(f)).name
        if name.startswith("libdiscon") and name.endswith((".so", ".dylib", ".dll")):
            return Path(dist.locate_file(f)).resolve()
    raise DeckError("the installed rosco package ships no libdiscon library")


def failing_file(err):
    """Name of the file a deck reader was parsing when it raised ``err``, if it can be found.

    ``openfast_io`` raises bare ``IndexError``/``ValueError`` on a truncated input file
    without naming it; the innermost traceback frame holding an open file object (or a
    ``*file*`` path variable naming an existing file) tells which file it was.

    Parameters
    ----------
    err : BaseException
        The exception raised by the reader.

    Returns
    -------
    str or None
        The file's path, or ``None`` if no frame names one.
    """
    import io

    tb, frames = err.__traceback__, []
    while tb is not None:
        frames.append(tb.tb_frame)
        tb = tb.tb_next
    for frame in reversed(frames):
        for value in frame.f_locals.values():
            if isinstance(value, io.IOBase) and isinstance(
                getattr(value, "name", None), str
            ):
                return value.name
        for key, value in frame.f_locals.items():
            if (
                "file" in key.lower()
                and isinstance(value, str)
                and Path(value).is_file()
            ):
                return value
    return None


# --- reading the deck ------------------------------------------------------------------------

#: The deck's hull StC files whose at-rest positions place TMDs 1..3 (rosco ships them next to
#: the UMaineSemi folder; the three outer column centres, 10 m below the still-water line).
DEFAULT_STC_FILES = tuple(f"StC-Force-Col{n}.dat" for n in (1, 2, 3))

_STC_KEYS = ("StC_P_X", "StC_P_Y", "StC_P_Z")


def default_stc_files(deck_dir=None):
    """The deck's hull StC files :data:`DEFAULT_STC_FILES`, in the deck folder or its parent.

    Parameters
    ----------
    deck_dir : str or path-like, optional
        Base deck folder (``None`` = rosco's deck, see :func:`base_deck_dir`).

    Returns
    -------
    list of pathlib.Path

    Raises
    ------
    DeckError
        If neither folder holds all three files.
    """
    folder = base_deck_dir(deck_dir)
    for base in (folder, folder.parent):
        files = [base / name for name in DEFAULT_STC_FILES]
        if all(f.is_file() for f in files):
            return files
    raise DeckError(
        f"no {list(DEFAULT_STC_FILES)} next to the deck {str(folder)!r}; set tmd.stc_files"
    )


def read_stc_values(path, keys):
    """Values of named inputs of a ServoDyn StC input file (``value  Name - comment`` lines).

    Parameters
    ----------
    path : path-like
        The StC file.
    keys : sequence of str
        Input names, e.g. ``StC_P_X`` or ``StC_Z_PSP``.

    Returns
    -------
    dict
        Name -> float.

    Raises
    ------
    DeckError
        If the file does not exist or lacks a key (or its value is not a number).
    """
    path = Path(path)
    if not path.is_file():
        raise DeckError(f"StC file {str(path)!r} does not exist")
    values = {}
    for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[1] in keys:
            try:
                values[parts[1]] = float(parts[0])
            except ValueError as err:
                raise DeckError(
                    f"StC file {str(path)!r}: {parts[1]} = {parts[0]!r} is not a number"
                ) from err
    missing = sorted(set(keys) - set(values))
    if missing:
        raise DeckError(f"StC file {str(path)!r} lacks {missing}")
    return values


def read_stc_positions(stc_files=None, deck_dir=None):
    """At-rest positions of the three hull TMDs, read from ServoDyn StC input files.

    Parameters
    ----------
    stc_files : sequence of path-like, optional
        One StC file per TMD (``StC_P_X/Y/Z`` are read). ``None`` (or empty) = the deck's
        :func:`default_stc_files`.
    deck_dir : str or path-like, optional
        Base deck folder for the default files (``None`` = rosco's deck).

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        x, y, z of TMDs 1..3 from the platform reference point. [m]

    Raises
    ------
    DeckError
        If the files are missing, not one per TMD, or lack a position key.
    """
    files = [Path(f) for f in stc_files] if stc_files else default_stc_files(deck_dir)
    for path in files:
        if not path.is_file():
            raise DeckError(f"StC file {str(path)!r} does not exist")
    if len(files) != len(DEFAULT_STC_FILES):
        raise DeckError(
            f"need one StC file per hull TMD ({len(DEFAULT_STC_FILES)}), got {len(files)}"
        )
    out = [read_stc_values(path, _STC_KEYS) for path in files]
    return np.array([[v[k] for k in _STC_KEYS] for v in out], dtype=float)


#: fowtwin's StC template of the hull TMDs (package data, written into every case deck).
STC_TEMPLATE = Path(__file__).parent / "openfast_templates" / "hull_tmd_StC.dat"


def stc_stop_positions(path=None):
    """The vertical end-stop positions of an StC file: ``(StC_Z_PSP, StC_Z_NSP)``. [m]

    The default stroke limit (``tmd.stroke_limit_m: null``) is the stop position of
    fowtwin's StC template :data:`STC_TEMPLATE`, the stops every generated deck writes.

    Parameters
    ----------
    path : path-like, optional
        StC file (default :data:`STC_TEMPLATE`).

    Returns
    -------
    tuple of float
        Positive and negative stop positions (PSP > 0 > NSP). [m]

    Raises
    ------
    DeckError
        If the file lacks them or they do not bracket 0.
    """
    path = STC_TEMPLATE if path is None else Path(path)
    v = read_stc_values(path, ("StC_Z_PSP", "StC_Z_NSP"))
    psp, nsp = v["StC_Z_PSP"], v["StC_Z_NSP"]
    if not psp > 0 > nsp:
        raise DeckError(
            f"StC file {str(path)!r}: stops StC_Z_PSP = {psp} m, StC_Z_NSP = {nsp} m must "
            "bracket the rest position (PSP > 0 > NSP)"
        )
    return psp, nsp


#: The rosco module that openfast_io imports only to read and write ROSCO's DISCON file (and
#: with it all of WISDEM: seconds per process).
_ROSCO_UTILITIES = "rosco.toolbox.utilities"


def openfast_io_module(name, *, rosco):
    """``openfast_io.{name}`` (``FAST_reader`` or ``FAST_writer``), imported without
    rosco's toolbox unless ``rosco`` is true.

    Blocking it (``None`` in ``sys.modules`` while the module loads) makes openfast_io's
    guarded import fail, so the module loads in well under a second and skips only its
    DISCON step (its flag ``ROSCO`` is false). A module first loaded that way is loaded
    again with rosco when a caller needs the DISCON file (``rosco=True``); if rosco is
    already loaded it is used as is.

    Parameters
    ----------
    name : str
    rosco : bool
        The caller reads or writes the DISCON file through openfast_io.

    Returns
    -------
    module
    """
    full = f"openfast_io.{name}"
    module = sys.modules.get(full)
    if module is None:
        if rosco or _ROSCO_UTILITIES in sys.modules:
            return importlib.import_module(full)
        sys.modules[_ROSCO_UTILITIES] = None
        try:
            return importlib.import_module(full)
        finally:
            del sys.modules[_ROSCO_UTILITIES]
    if rosco and not getattr(module, "ROSCO", True):
        return importlib.reload(module)
    return module


def read_deck(deck_dir=None):
    """Read the parts of an OpenFAST deck the surrogate needs, with ``openfast_io``.

    Parameters
    ----------
    deck_dir : str or path-like, optional
        Deck folder (one ``.fst``); ``None`` = rosco's IEA-15-240-RWT-UMaineSemi deck.

    Returns
    -------
    dict
        ``fst``, ``elastodyn``, ``tower``, ``blade``, ``hydrodyn``, ``seastate`` (the
        openfast_io dictionaries), ``moordyn_file`` and ``deck_dir`` (paths).

    Raises
    ------
    DeckError
        If the deck has no ElastoDyn, HydroDyn (potential flow) or MoorDyn file, or a file
        cannot be parsed.
    """
    reader_class = openfast_io_module("FAST_reader", rosco=False).InputReader_OpenFAST
    fst_path = deck_file(deck_dir)
    folder = fst_path.parent
    reader = reader_class()
    reader.FAST_InputFile = fst_path.name
    reader.FAST_directory = str(folder)
    current = fst_path  # the file being read, named in the error
    try:
        reader.read_MainInput()
        fst = reader.fst_vt["Fst"]
        for key in ("EDFile", "HydroFile", "SeaStFile", "MooringFile"):
            if str(fst.get(key, "unused")).strip('"') in ("unused", "none", ""):
                raise DeckError(f"{fst_path}: {key} is unused; the surrogate needs it")
        if int(fst.get("CompMooring", 0)) != 3:
            raise DeckError(
                f"{fst_path}: CompMooring = {fst.get('CompMooring')!r}; the surrogate needs a "
                "MoorDyn mooring (CompMooring = 3)"
            )
        current = Path(folder, fst["EDFile"])
        reader.read_ElastoDyn(str(current))
        ed = reader.fst_vt["ElastoDyn"]
        ed_dir = current.parent
        current = Path(ed_dir, ed["TwrFile"])
        reader.read_ElastoDynTower(str(current))
        current = Path(ed_dir, ed["BldFile1"])
        reader.read_ElastoDynBlade(str(current))
        current = Path(folder, fst["HydroFile"])
        reader.read_HydroDyn(str(current))
        current = Path(folder, fst["SeaStFile"])
        reader.read_SeaState(str(current))
    except DeckError:
        raise
    except (OSError, ValueError, IndexError, KeyError, TypeError) as err:
        raise DeckError(
            f"{current}: truncated or malformed deck file, openfast_io cannot read it "
            f"({type(err).__name__}: {err}) (deck {fst_path})"
        ) from err
    blade = reader.fst_vt["ElastoDynBlade"]
    return {
        "deck_dir": folder,
        "fst": fst,
        "elastodyn": ed,
        "tower": reader.fst_vt["ElastoDynTower"],
        "blade": blade[0] if isinstance(blade, list) else blade,
        "hydrodyn": reader.fst_vt["HydroDyn"],
        "seastate": reader.fst_vt["SeaState"],
        "moordyn_file": Path(folder, fst["MooringFile"]),
    }
