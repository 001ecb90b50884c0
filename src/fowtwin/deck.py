"""Locate and check the OpenFAST base deck (the IEA-15-240-RWT-UMaineSemi deck of ``rosco``).

The deck and ROSCO's controller library are found through the ``rosco`` distribution's
metadata (its list of installed files), without importing rosco: importing its toolbox
imports all of WISDEM, seconds per process. Look-ups are cached per process.
"""

from __future__ import annotations

import functools
import importlib.metadata
from pathlib import Path

from fowtwin.errors import DeckError

__all__ = [
    "ROSCO_DECK",
    "base_deck_dir",
    "deck_file",
    "failing_file",
    "rosco_discon_library",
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
