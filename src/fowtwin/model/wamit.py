"""WAMIT output readers of the base deck's potential-flow data (dimensional, all six modes).

HydroDyn's ``PotFile`` root names the WAMIT files: ``.hst`` (hydrostatic restoring), ``.1``
(added mass and radiation damping), ``.3`` (first-order excitation), ``.12d``
(difference-frequency QTF). WAMIT writes them non-dimensionalised by the water density rho,
gravity g and the length scale ``WAMITULEN`` L; each reader restores the dimensions with the
exponent of L that the WAMIT manual gives for the coefficient (one more L per rotational
index). :func:`hull_block` keeps the surrogate's hull DOFs (surge, heave, pitch).

References
----------
.. [1] WAMIT, Inc., "WAMIT User Manual", version 7: the definitions of the non-dimensional
   hydrostatic, added-mass and damping, exciting-force and second-order (QTF) coefficients
   in the chapter on output.
.. [2] C. Allen et al., "Definition of the UMaine VolturnUS-S Reference Platform Developed for
   the IEA Wind 15-Megawatt Offshore Reference Wind Turbine", NREL/TP-5000-76773, 2020.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fowtwin.errors import DeckError
from fowtwin.model import HULL_INDEX

__all__ = [
    "hull_block",
    "read_wamit_1",
    "read_wamit_3",
    "read_wamit_12d",
    "read_wamit_hst",
]


def hull_block(mat6):
    """The (surge, heave, pitch) block of a 6 x 6 matrix, shape (3, 3)."""
    return np.asarray(mat6)[np.ix_(HULL_INDEX, HULL_INDEX)]


def _wamit_k(i, j):
    """Length exponent offset of a WAMIT coefficient: 1 for each rotational index (1-based)."""
    return int(i >= 4) + int(j >= 4)


def _wamit_table(path, columns):
    """A numeric WAMIT table with ``columns`` columns; DeckError naming the file if not."""
    try:
        data = np.loadtxt(path, ndmin=2)
    except (OSError, ValueError) as err:
        raise DeckError(f"{path}: truncated or malformed WAMIT file ({err})") from err
    if data.shape[0] == 0 or data.shape[1] != columns:
        raise DeckError(
            f"{path}: truncated or malformed WAMIT file ({data.shape[1]} columns, "
            f"expected {columns})"
        )
    return data


def read_wamit_hst(path, *, rho, g, ulen=1.0):
    """Hydrostatic restoring matrix from a WAMIT ``.hst`` file.

    Parameters
    ----------
    path : path-like
        ``.hst`` file (columns I, J, C-bar).
    rho, g, ulen : float
        Water density [kg m-3], gravity [m s-2], WAMIT length scale ``WAMITULEN`` [m].

    Returns
    -------
    numpy.ndarray, shape (6, 6)
        ``C = C-bar rho g L^k`` with k = 2, 3, 4 for translation-translation, mixed and
        rotation-rotation. [N m-1, N, N m rad-1]
    """
    c = np.zeros((6, 6))
    for i, j, v in _wamit_table(path, 3):
        i, j = int(i), int(j)
        c[i - 1, j - 1] = v * rho * g * ulen ** (2 + _wamit_k(i, j))
    return c


def read_wamit_1(path, *, rho, ulen=1.0):
    """Added mass and radiation damping from a WAMIT ``.1`` file.

    ``PER = -1`` is zero frequency and ``PER = 0`` infinite frequency (HydroDyn convention).

    Returns
    -------
    dict
        ``omega`` (n,) [rad s-1], ``A`` and ``B`` (n, 6, 6) [kg, N s m-1 ...], ``A0`` and
        ``Ainf`` (6, 6). ``A = A-bar rho L^k``, ``B = B-bar rho omega L^k``, k = 3, 4, 5.
    """
    rows = [
        line.split() for line in Path(path).read_text().splitlines() if line.strip()
    ]
    try:  # PER <= 0 rows have 4 columns (no damping), the others 5
        data = np.array([[float(v) for v in r] + [0.0] * (5 - len(r)) for r in rows])
        bad = [
            k for k, r in enumerate(rows) if len(r) != (4 if float(r[0]) <= 0 else 5)
        ]
    except ValueError as err:
        raise DeckError(f"{path}: malformed WAMIT .1 file ({err})") from err
    if bad or data.size == 0:
        raise DeckError(
            f"{path}: truncated or malformed WAMIT .1 file (row {bad[0] + 1 if bad else 1} "
            "has the wrong number of columns: PER I J A [B])"
        )
    per = data[:, 0]
    pos = np.unique(per[per > 0])
    omega = np.sort(2 * np.pi / pos)
    n = omega.size
    a = np.zeros((n, 6, 6))
    b = np.zeros((n, 6, 6))
    a0 = np.zeros((6, 6))
    ainf = np.zeros((6, 6))
    for row in data:
        p, i, j = row[0], int(row[1]) - 1, int(row[2]) - 1
        scale = rho * ulen ** (3 + _wamit_k(i + 1, j + 1))
        if p < 0:
            a0[i, j] = row[3] * scale
        elif p == 0:
            ainf[i, j] = row[3] * scale
        else:
            w = 2 * np.pi / p
            k = int(np.argmin(np.abs(omega - w)))
            a[k, i, j] = row[3] * scale
            b[k, i, j] = row[4] * scale * w
    return {"omega": omega, "A": a, "B": b, "A0": a0, "Ainf": ainf}


def read_wamit_3(path, *, rho, g, ulen=1.0, heading=0.0):
    """First-order wave excitation per unit amplitude from a WAMIT ``.3`` file.

    Returns
    -------
    dict
        ``omega`` (n,) [rad s-1] and ``X`` (n, 6) complex, convention ``Re{X e^{i w t}}``
        relative to the elevation at the origin, for ``heading`` [deg]. [N m-1, N m m-1]

    Raises
    ------
    DeckError
        If the file has no data for the heading.
    """
    data = _wamit_table(path, 7)
    sel = data[np.isclose(data[:, 1], heading)]
    if sel.size == 0:
        raise DeckError(f"{path}: no excitation for wave heading {heading} deg")
    sel = sel[sel[:, 0] > 0]
    omega = np.sort(np.unique(2 * np.pi / sel[:, 0]))
    x = np.zeros((omega.size, 6), dtype=complex)
    for row in sel:
        i = int(row[2]) - 1
        k = int(np.argmin(np.abs(omega - 2 * np.pi / row[0])))
        x[k, i] = (row[5] + 1j * row[6]) * rho * g * ulen ** (2 + int(i >= 3))
    return {"omega": omega, "X": x}


def read_wamit_12d(path, *, rho, g, ulen=1.0, heading=0.0):
    """Difference-frequency QTF from a WAMIT ``.12d`` file, both triangles.

    Returns
    -------
    dict
        ``omega`` (n,) [rad s-1] and ``T`` (n, n, 6) complex with ``T[j, k] = conj(T[k, j])``,
        scaled by ``rho g L^k`` (k = 1 for forces, 2 for moments). [N m-2, N m m-2]
    """
    data = _wamit_table(path, 9)
    sel = data[np.isclose(data[:, 2], heading) & np.isclose(data[:, 3], heading)]
    if sel.size == 0:
        raise DeckError(f"{path}: no QTF for wave heading {heading} deg")
    w1 = 2 * np.pi / sel[:, 0]
    w2 = 2 * np.pi / sel[:, 1]
    omega = np.unique(np.round(np.concatenate([w1, w2]), 10))
    n = omega.size
    t = np.zeros((n, n, 6), dtype=complex)
    j = np.searchsorted(omega, np.round(w1, 10))
    k = np.searchsorted(omega, np.round(w2, 10))
    i = sel[:, 4].astype(int) - 1
    val = (sel[:, 7] + 1j * sel[:, 8]) * rho * g * ulen ** (1 + (i >= 3))
    t[j, k, i] = val
    t[k, j, i] = np.conj(val)
    return {"omega": omega, "T": t}
