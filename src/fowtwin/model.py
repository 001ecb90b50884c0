"""The surrogate's model, built from the OpenFAST base deck (DESIGN §3, surrogate-design note).

Everything comes from the deck that OpenFAST itself would run, read with ``openfast_io``:

* ElastoDyn mass properties with ElastoDyn's own discretisation (``TwrNodes`` tower elements,
  ``BldNodes`` blade elements on the coned, tilted rotor, point masses of yaw bearing, nacelle
  and hub) -> rigid-body mass matrix about the platform reference point (PRP);
* the WAMIT files named by HydroDyn's ``PotFile``: ``.hst`` (hydrostatics), ``.1`` (added mass
  and radiation damping), ``.3`` (first-order excitation), ``.12d`` (difference-frequency QTF),
  dimensionalised with the deck's ``WtrDens``, ``Gravity`` and ``WAMITULEN``;
* the gravity restoring ``-g sum(m z)`` (the ``.hst`` has its CoG at the origin);
* the MoorDyn file, linearised with MoorPy about the static equilibrium;
* HydroDyn's ``AddBLin``/``AddBQuad`` (the quadratic part is linearised per case by the engine);
* the three vertical hull TMDs (positions from the deck's ``StC-Force-Col*.dat`` files) with
  the mass bookkeeping of option A of the design note: the TMD masses are taken out of the
  platform ballast, so the model with locked TMDs is exactly the deck;
* a project-fitted radiation-memory state space (ERA of the impulse-response function).

:func:`build_model` returns all of it as one :class:`xarray.Dataset` (``results/model/
surrogate.nc``); complex data are split into ``_re``/``_im`` parts.

Coordinates are OpenFAST's: x downwind along wave heading 0, z up, origin at the PRP on the
still-water line, pitch positive about +y (tower top towards +x). Hull DOFs are
``dof = (surge, heave, pitch)``.
"""

from __future__ import annotations

import hashlib
import logging
from pathlib import Path

import numpy as np
import scipy.linalg
import scipy.optimize
import xarray as xr

from fowtwin import __version__
from fowtwin.deck import deck_file
from fowtwin.errors import DeckError

__all__ = [
    "DOFS",
    "HULL_INDEX",
    "build_model",
    "era_fit",
    "mass_properties",
    "model_hash",
    "mooring_system",
    "natural_periods",
    "radiation_irf",
    "read_deck",
    "read_stc_positions",
    "read_wamit_1",
    "read_wamit_3",
    "read_wamit_12d",
    "read_wamit_hst",
    "static_equilibrium",
]

logger = logging.getLogger(__name__)

#: Hull degrees of freedom of the surrogate, in order.
DOFS = ("surge", "heave", "pitch")

#: Index of each hull DOF among WAMIT's six modes (0-based).
HULL_INDEX = (0, 2, 4)


# --------------------------------------------------------------------------------------
# deck reading
# --------------------------------------------------------------------------------------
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
    from openfast_io.FAST_reader import InputReader_OpenFAST

    fst_path = deck_file(deck_dir)
    folder = fst_path.parent
    reader = InputReader_OpenFAST()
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


def read_stc_positions(stc_files):
    """At-rest positions of structural controllers from StC input files.

    Parameters
    ----------
    stc_files : sequence of path-like
        ServoDyn StC input files (one per TMD).

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        ``StC_P_X``, ``StC_P_Y``, ``StC_P_Z`` of each file. [m]

    Raises
    ------
    DeckError
        If a file is missing or lacks one of the three keys.
    """
    out = []
    for path in stc_files:
        path = Path(path)
        if not path.is_file():
            raise DeckError(f"StC file {str(path)!r} does not exist")
        values = {}
        for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
            parts = line.split()
            if len(parts) >= 2 and parts[1] in ("StC_P_X", "StC_P_Y", "StC_P_Z"):
                values[parts[1]] = float(parts[0])
        missing = {"StC_P_X", "StC_P_Y", "StC_P_Z"} - set(values)
        if missing:
            raise DeckError(f"StC file {str(path)!r} lacks {sorted(missing)}")
        out.append([values["StC_P_X"], values["StC_P_Y"], values["StC_P_Z"]])
    return np.array(out, dtype=float)


def default_stc_files(deck_dir):
    """The deck's hull StC files ``StC-Force-Col{1,2,3}.dat`` (in the deck or its parent)."""
    folder = Path(deck_dir)
    for base in (folder, folder.parent):
        files = [base / f"StC-Force-Col{n}.dat" for n in (1, 2, 3)]
        if all(f.is_file() for f in files):
            return files
    raise DeckError(
        f"no StC-Force-Col1..3.dat next to the deck {str(folder)!r}; set tmd.stc_files"
    )


# --------------------------------------------------------------------------------------
# WAMIT readers (dimensional output, hull DOFs only)
# --------------------------------------------------------------------------------------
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


# --------------------------------------------------------------------------------------
# mass properties
# --------------------------------------------------------------------------------------
def _interp_fraction(frac, values, at):
    return np.interp(at, np.asarray(frac, float), np.asarray(values, float))


def mass_properties(ed, tower, blade):
    """Point-mass model of the turbine with ElastoDyn's own discretisation.

    Parameters
    ----------
    ed, tower, blade : dict
        openfast_io dictionaries of the ElastoDyn main, tower and blade files.

    Returns
    -------
    dict
        ``parts``: name -> (mass [kg], x [m], z [m]) of each part's centre of mass;
        ``points``: arrays ``m``, ``x``, ``z`` of all point masses (platform first);
        ``platform_inertia``: PtfmPIner about the platform CM [kg m2];
        ``total_mass`` [kg]; ``tower_base_height`` [m].

    Notes
    -----
    Tower: ``TwrNodes`` elements between ``TowerBsHt`` and ``TowerHt``, density ``TMassDen``
    interpolated at the element centres. Blades: ``BldNodes`` elements from ``HubRad`` to
    ``TipRad`` on a straight pitch axis coned by ``PreCone`` about an apex at
    ``OverHang c1 + Twr2Shft z`` with ``c1 = (cos ShftTilt, sin ShftTilt)``, azimuths 0, 120,
    240 deg. Only the platform carries rotational inertia about y (ElastoDyn's nacelle, hub and
    generator inertias are about the yaw and shaft axes).
    """
    parts = {}
    pts_m, pts_x, pts_z = [], [], []

    def add(name, m, x, z):
        m, x, z = (np.atleast_1d(np.asarray(v, float)) for v in (m, x, z))
        pts_m.append(m)
        pts_x.append(x)
        pts_z.append(z)
        mt = m.sum()
        parts[name] = (float(mt), float((m * x).sum() / mt), float((m * z).sum() / mt))

    add("platform", ed["PtfmMass"], ed["PtfmCMxt"], ed["PtfmCMzt"])
    # tower
    n_t = int(ed["TwrNodes"])
    h_b, h_t = float(ed["TowerBsHt"]), float(ed["TowerHt"])
    dl = (h_t - h_b) / n_t
    frac = (np.arange(n_t) + 0.5) / n_t
    rho_t = _interp_fraction(tower["HtFract"], tower["TMassDen"], frac) * float(
        tower.get("AdjTwMa", 1.0)
    )
    add("tower", rho_t * dl, np.zeros(n_t), h_b + frac * (h_t - h_b))
    add("yaw_bearing", ed["YawBrMass"], 0.0, h_t)
    add("nacelle", ed["NacMass"], ed["NacCMxn"], h_t + float(ed["NacCMzn"]))
    tilt = np.deg2rad(float(ed["ShftTilt"]))
    c1 = np.array([np.cos(tilt), np.sin(tilt)])
    c3 = np.array([-np.sin(tilt), np.cos(tilt)])
    apex = float(ed["OverHang"]) * c1 + np.array([0.0, h_t + float(ed["Twr2Shft"])])
    hub = apex + float(ed["HubCM"]) * c1
    add("hub", ed["HubMass"], hub[0], hub[1])
    # blades
    n_b = int(ed["BldNodes"])
    r_hub, r_tip = float(ed["HubRad"]), float(ed["TipRad"])
    dr = (r_tip - r_hub) / n_b
    bfrac = (np.arange(n_b) + 0.5) / n_b
    rho_b = _interp_fraction(blade["BlFract"], blade["BMassDen"], bfrac) * float(
        blade.get("AdjBlMs", 1.0)
    )
    r = r_hub + bfrac * (r_tip - r_hub)
    bm, bx, bz = [], [], []
    n_bl = int(ed["NumBl"])
    for b in range(n_bl):
        psi = 2 * np.pi * b / n_bl
        cone = np.deg2rad(float(ed.get(f"PreCone({b + 1})", ed.get("PreCone(1)", 0.0))))
        direction = np.sin(cone) * c1 + np.cos(cone) * np.cos(psi) * c3
        pos = apex[:, None] + r[None, :] * direction[:, None]
        tip_mass = float(ed.get(f"TipMass({b + 1})", 0.0))
        bm.append(np.append(rho_b * dr, tip_mass))
        tip = apex + r_tip * direction
        bx.append(np.append(pos[0], tip[0]))
        bz.append(np.append(pos[1], tip[1]))
    add("blades", np.concatenate(bm), np.concatenate(bx), np.concatenate(bz))
    m = np.concatenate(pts_m)
    return {
        "parts": parts,
        "points": {"m": m, "x": np.concatenate(pts_x), "z": np.concatenate(pts_z)},
        "platform_inertia": float(ed["PtfmPIner"]),
        "platform_roll_inertia": float(ed["PtfmRIner"]),
        "platform_yaw_inertia": float(ed["PtfmYIner"]),
        "total_mass": float(m.sum()),
        "tower_base_height": h_b,
    }


def rigid_body_matrix(m, x, z, inertia_y=0.0):
    """Mass matrix about the PRP in (surge, heave, pitch) of point masses.

    A point (x, z) moves by ``dx = x_s + z theta``, ``dz = z_h - x theta``.

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        [kg, kg m, kg m2]
    """
    m, x, z = (np.asarray(v, float) for v in (m, x, z))
    mt, sx, sz = m.sum(), (m * x).sum(), (m * z).sum()
    j = (m * (x**2 + z**2)).sum() + inertia_y
    return np.array([[mt, 0.0, sz], [0.0, mt, -sx], [sz, -sx, j]])


# --------------------------------------------------------------------------------------
# mooring
# --------------------------------------------------------------------------------------
def mooring_system(moordyn_file, depth):
    """A MoorPy system of a MoorDyn file with its ``Vessel`` points on one coupled body.

    Parameters
    ----------
    moordyn_file : path-like
        MoorDyn input file of the deck.
    depth : float
        Water depth [m].

    Returns
    -------
    moorpy.System
        Initialised system; ``system.bodyList[0]`` is the platform at the PRP.
    """
    import contextlib
    import io

    import moorpy

    with contextlib.redirect_stdout(io.StringIO()):
        ms = moorpy.System(file=str(moordyn_file), depth=float(depth))
        body = ms.addBody(-1, np.zeros(6))
        n_vessel = 0
        for p in ms.pointList:
            if p.type == -1:
                rel = np.array(p.r, float)
                p.type = 1
                body.attachPoint(p.number, rel)
                n_vessel += 1
        if n_vessel == 0:
            raise DeckError(
                f"{moordyn_file}: no Vessel points to attach to the platform"
            )
        ms.initialize()
    return ms


def _mooring_state(ms, q):
    """Mooring force (surge, heave, pitch) and fairlead tensions at hull pose q."""
    body = ms.bodyList[0]
    body.setPosition([q[0], 0.0, q[1], 0.0, q[2], 0.0])
    ms.solveEquilibrium()
    f = body.getForces(lines_only=True)
    tension = np.array([line.TB for line in ms.lineList])
    return f[list(HULL_INDEX)], tension


def fairlead_tensions(ms, q):
    """Fairlead tensions [N] of every mooring line at hull pose q = (surge, heave, pitch)."""
    return _mooring_state(ms, q)[1]


def mooring_stiffness(ms, q):
    """Linearised mooring stiffness (3x3, surge/heave/pitch) from MoorPy at pose q."""
    _mooring_state(ms, q)
    k = ms.getCoupledStiffnessA(lines_only=True)
    return k[np.ix_(HULL_INDEX, HULL_INDEX)]


def static_equilibrium(
    ms, *, c_hst, buoyancy, weight, first_moment_x, first_moment_z, g, fixed_surge=None
):
    """Static pose of the hull under weight, buoyancy, hydrostatics and nonlinear mooring.

    Parameters
    ----------
    ms : moorpy.System
        From :func:`mooring_system`.
    c_hst : array (3, 3)
        Linear hydrostatic restoring (surge, heave, pitch). [SI]
    buoyancy, weight : float
        ``rho g V0`` and the total weight ``M g``. [N]
    first_moment_x, first_moment_z : float
        ``sum(m x)`` and ``sum(m z)`` of all masses. [kg m]
    g : float
        Gravity [m s-2].
    fixed_surge : float, optional
        Hold surge at this offset (mooring offset test) and balance heave and pitch. [m]

    Returns
    -------
    numpy.ndarray, shape (3,)
        (surge [m], heave [m], pitch [rad]).
    """

    def residual(q):
        f_moor, _ = _mooring_state(ms, q)
        f_hst = -c_hst @ q
        th = q[2]
        grav_m = g * (first_moment_x * np.cos(th) + first_moment_z * np.sin(th))
        return np.array(
            [
                f_moor[0] + f_hst[0],
                buoyancy - weight + f_moor[1] + f_hst[1],
                f_moor[2] + f_hst[2] + grav_m,
            ]
        )

    free = [0, 1, 2] if fixed_surge is None else [1, 2]
    q = np.zeros(3) if fixed_surge is None else np.array([fixed_surge, 0.0, 0.0])
    c_grav = np.diag([0.0, 0.0, -g * first_moment_z])
    for _ in range(50):  # Newton with the linearised restoring as Jacobian
        r = residual(q)
        jac = c_hst + c_grav + mooring_stiffness(ms, q)
        step = np.linalg.solve(jac[np.ix_(free, free)], r[free])
        q[free] += step
        if np.all(np.abs(step) < np.array([1e-9, 1e-9, 1e-11])[free]):
            break
    if np.max((np.abs(residual(q)) / np.array([1e4, 1e5, 1e6]))[free]) > 1.0:
        raise DeckError(f"static equilibrium did not converge (pose {q})")
    return q


# --------------------------------------------------------------------------------------
# radiation memory state space
# --------------------------------------------------------------------------------------
def radiation_irf(omega, b, t):
    """Radiation impulse-response function ``K(t) = 2/pi int_0^inf B(w) cos(w t) dw``.

    Parameters
    ----------
    omega : array (n,)
        Frequencies of B, increasing, > 0 [rad s-1]; B(0) = 0 is added.
    b : array (n, ...)
        Radiation damping on ``omega``.
    t : array (m,)
        Times [s].

    Returns
    -------
    numpy.ndarray, shape (m, ...)
        K(t) [units of B per s].
    """
    w = np.concatenate([[0.0], omega])
    bb = np.concatenate([np.zeros((1,) + b.shape[1:]), b])
    wf = np.linspace(0.0, w[-1], int(round(w[-1] / 0.002)) + 1)
    flat = bb.reshape(bb.shape[0], -1)
    bf = np.stack([np.interp(wf, w, flat[:, k]) for k in range(flat.shape[1])], axis=1)
    kern = np.cos(np.outer(t, wf))
    out = (2 / np.pi) * np.trapezoid(kern[:, :, None] * bf[None, :, :], wf, axis=1)
    return out.reshape((t.size,) + b.shape[1:])


def era_fit(markov, dt, order):
    """Eigensystem Realisation of sampled impulse responses as a continuous state space.

    Parameters
    ----------
    markov : array (n, p, q)
        Impulse response ``K(k dt)``, k = 0..n-1, of p outputs to q inputs.
    dt : float
        Sample step [s].
    order : int
        Number of states.

    Returns
    -------
    (A, B, C) : numpy arrays
        ``K(t) ~ C expm(A t) B`` with A (order, order), B (order, q), C (p, order).
    """
    n, p, q = markov.shape
    rows = (n - 1) // 2
    cols = n - 1 - rows
    h0 = np.block([[markov[i + j] for j in range(cols)] for i in range(rows)])
    h1 = np.block([[markov[i + j + 1] for j in range(cols)] for i in range(rows)])
    u, s, vt = np.linalg.svd(h0, full_matrices=False)
    u, s, vt = u[:, :order], s[:order], vt[:order]
    sq = np.sqrt(s)
    ad = (u / sq).T @ h1 @ (vt.T / sq)
    b = (sq[:, None] * vt)[:, :q]
    c = (u * sq)[:p, :]
    lam, vec = np.linalg.eig(ad)
    ac = (vec @ np.diag(np.log(lam.astype(complex)) / dt) @ np.linalg.inv(vec)).real
    return ac, b, c


def radiation_state_space(
    omega, b, *, dt=0.2, tmax=60.0, heave_order=8, surge_pitch_order=20
):
    """Project-fitted radiation memory (ERA): heave SISO plus a 2x2 surge-pitch block.

    Parameters
    ----------
    omega : array (n,)
        WAMIT frequencies [rad s-1].
    b : array (n, 3, 3)
        Radiation damping of the hull DOFs (surge, heave, pitch).
    dt, tmax : float
        Sampling of the impulse response [s].
    heave_order, surge_pitch_order : int
        States of the two blocks.

    Returns
    -------
    (A, B, C) : numpy arrays
        Memory force ``mu = C xi``, ``xi' = A xi + B qdot`` (hull velocities).
    """
    t = np.arange(0.0, tmax + dt / 2, dt)
    k = radiation_irf(omega, b, t)
    ah, bh, ch = era_fit(k[:, 1:2, 1:2], dt, heave_order)
    scale = np.sqrt(abs(k[0, 2, 2] / k[0, 0, 0]))
    d = np.diag([1.0, 1.0 / scale])
    ksp = k[:, [0, 2]][:, :, [0, 2]]
    ksp = np.einsum("ij,tjk,kl->til", d, ksp, d)
    asp, bsp, csp = era_fit(ksp, dt, surge_pitch_order)
    dinv = np.linalg.inv(d)
    bsp, csp = bsp @ dinv, dinv @ csp
    n = heave_order + surge_pitch_order
    a = scipy.linalg.block_diag(ah, asp)
    bb = np.zeros((n, 3))
    cc = np.zeros((3, n))
    bb[:heave_order, 1] = bh[:, 0]
    cc[1, :heave_order] = ch[0]
    bb[heave_order:, [0, 2]] = bsp
    cc[[0, 2], heave_order:] = csp
    return a, bb, cc


def radiation_transfer(a, b, c, omega):
    """``K(i w) = C (i w I - A)^-1 B`` of the memory state space, shape (n, 3, 3)."""
    eye = np.eye(a.shape[0])
    return np.stack(
        [c @ np.linalg.solve(1j * w * eye - a, b) for w in np.atleast_1d(omega)]
    )


def radiation_fit_error(omega, a_w, b_w, ainf, ss, band=(0.15, 2.0)):
    """Max error of the fitted K(iw) against WAMIT's ``B + i w (A - Ainf)`` in a band.

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        Max |error| over the band divided by ``sqrt(max|K_ii| max|K_jj|)``. [-]
    """
    sel = (omega >= band[0]) & (omega <= band[1])
    w = omega[sel]
    target = b_w[sel] + 1j * w[:, None, None] * (a_w[sel] - ainf[None])
    fit = radiation_transfer(*ss, w)
    peak = np.abs(target).max(axis=0)
    scale = np.sqrt(np.outer(np.diag(peak), np.diag(peak)))
    return np.abs(fit - target).max(axis=0) / scale


# --------------------------------------------------------------------------------------
# natural periods
# --------------------------------------------------------------------------------------
def natural_periods(mass, stiffness, omega, added_mass, *, n_iter=30):
    """Coupled natural periods with frequency-dependent added mass.

    Solves ``det(K - w^2 (M + A(w))) = 0`` mode by mode: ``w_{n+1}`` = k-th eigenfrequency of
    ``(K, M + A(w_n))``, starting from the highest-frequency A.

    Parameters
    ----------
    mass, stiffness : array (n, n)
        Structural mass and restoring (same DOF order as ``added_mass``).
    omega : array (m,)
        Frequencies of ``added_mass`` [rad s-1].
    added_mass : array (m, n, n)
        A(w); interpolated linearly, held constant outside ``omega``.

    Returns
    -------
    numpy.ndarray, shape (n,)
        Natural period of the mode dominated (in kinetic energy) by each DOF. [s]
    """
    n = mass.shape[0]

    def a_at(w):
        flat = added_mass.reshape(added_mass.shape[0], -1)
        return np.array(
            [np.interp(w, omega, flat[:, k]) for k in range(flat.shape[1])]
        ).reshape(n, n)

    periods = np.full(n, np.inf)
    for mode in range(n):
        w = omega[-1]
        for _ in range(n_iter):
            lam, vec = scipy.linalg.eig(stiffness, mass + a_at(w))
            order = np.argsort(lam.real)
            lam, vec = lam.real[order], vec[:, order].real
            w_new = np.sqrt(max(lam[mode], 0.0))
            if abs(w_new - w) < 1e-10:
                break
            w = w_new
        v = vec[:, mode]
        energy = np.abs(v * ((mass + a_at(w)) @ v))
        periods[int(np.argmax(energy))] = 2 * np.pi / w if w > 0 else np.inf
    return periods


# --------------------------------------------------------------------------------------
# model assembly
# --------------------------------------------------------------------------------------
def _cut(mat6):
    return np.asarray(mat6)[np.ix_(HULL_INDEX, HULL_INDEX)]


def model_hash(ds):
    """SHA-256 (16 hex digits) of a model dataset's numeric content."""
    h = hashlib.sha256()
    for name in sorted(map(str, ds.data_vars)):
        h.update(name.encode())
        h.update(np.ascontiguousarray(ds[name].values, dtype=float).tobytes())
    return h.hexdigest()[:16]


def _mat(values, units, long_name):
    return (
        ("dof", "dof2"),
        np.asarray(values, float),
        {"units": units, "long_name": long_name},
    )


def build_model(
    deck_dir=None,
    *,
    tmd_mass=686000.0,
    stc_files=None,
    radiation_dt=0.2,
    radiation_tmax=60.0,
    heave_states=8,
    surge_pitch_states=20,
    mooring_dynamics="moordyn",
    mooring_amplitudes=(2.0, 1.0, 1.5),
    mooring_cycles=2,
):
    """Build the surrogate model dataset from an OpenFAST deck.

    Parameters
    ----------
    deck_dir : path-like, optional
        Deck folder; ``None`` = rosco's IEA-15-240-RWT-UMaineSemi deck.
    tmd_mass : float
        Mass of each hull TMD [kg] (eq. 8); taken out of the platform ballast (option A).
    stc_files : sequence of path-like, optional
        StC files giving the TMD positions; default ``StC-Force-Col{1,2,3}.dat`` next to the
        deck.
    radiation_dt, radiation_tmax : float
        Sampling of the radiation impulse response for the ERA fit [s].
    heave_states, surge_pitch_states : int
        States of the heave and surge-pitch radiation blocks.
    mooring_dynamics : {"moordyn", "none"}
        Mooring-line inertia and damping (the dynamic-mooring effect): identified from
        forced harmonic fairlead motion of the deck's MoorDyn file at the quasi-static
        natural periods (:func:`identify_mooring_dynamics`), or none (quasi-static mooring).
    mooring_amplitudes : (float, float, float)
        Forcing amplitudes of the identification: surge [m], heave [m], pitch [deg].
    mooring_cycles : int
        Analysed cycles per identification run.

    Returns
    -------
    xarray.Dataset
        The model (see the module docstring); attrs carry ``model_hash``.

    Raises
    ------
    DeckError
        If the deck cannot be read, or the TMD mass exceeds the platform mass.
    """
    deck = read_deck(deck_dir)
    folder = deck["deck_dir"]
    fst, ed, hd, ss = deck["fst"], deck["elastodyn"], deck["hydrodyn"], deck["seastate"]
    rho, g = float(fst["WtrDens"]), float(fst["Gravity"])
    depth = float(fst["WtrDpth"])
    ulen = float(np.atleast_1d(hd["WAMITULEN"])[0])
    vol0 = float(np.atleast_1d(hd["PtfmVol0"])[0])
    heading = float(ss.get("WaveDir", 0.0))
    pot = Path(str(np.atleast_1d(hd["PotFile"])[0]).strip('"'))
    if not pot.is_absolute():
        pot = folder / pot
    logger.info("reading the deck %s (WAMIT root %s)", folder, pot)

    mp = mass_properties(ed, deck["tower"], deck["blade"])
    pts = mp["points"]
    # TMDs (option A: mass out of the ballast)
    stc_files = stc_files or default_stc_files(folder)
    pos = read_stc_positions(stc_files)
    n_tmd = pos.shape[0]
    if n_tmd != 3:
        raise DeckError(f"expected 3 hull TMD StC files, got {n_tmd}")
    m_t = float(tmd_mass)
    if 3 * m_t >= float(ed["PtfmMass"]):
        raise DeckError(
            f"tmd.mass = {m_t} kg x 3 exceeds PtfmMass = {ed['PtfmMass']} kg"
        )
    m_rb = rigid_body_matrix(pts["m"], pts["x"], pts["z"], mp["platform_inertia"])
    sx, sz = float((pts["m"] * pts["x"]).sum()), float((pts["m"] * pts["z"]).sum())
    total_mass = mp["total_mass"]
    # option-A platform (for a native OpenFAST TMD model)
    p_m, p_x, p_z = mp["parts"]["platform"]
    opt_m = p_m - 3 * m_t
    opt_x = (p_m * p_x - m_t * pos[:, 0].sum()) / opt_m
    opt_y = -m_t * pos[:, 1].sum() / opt_m
    opt_z = (p_m * p_z - m_t * pos[:, 2].sum()) / opt_m
    iyy = (
        mp["platform_inertia"]
        + p_m * (p_x**2 + p_z**2)
        - m_t * (pos[:, 0] ** 2 + pos[:, 2] ** 2).sum()
        - opt_m * (opt_x**2 + opt_z**2)
    )
    ixx = (
        mp["platform_roll_inertia"]
        + p_m * p_z**2
        - m_t * (pos[:, 1] ** 2 + pos[:, 2] ** 2).sum()
        - opt_m * (opt_y**2 + opt_z**2)
    )
    izz = (
        mp["platform_yaw_inertia"]
        + p_m * p_x**2
        - m_t * (pos[:, 0] ** 2 + pos[:, 1] ** 2).sum()
        - opt_m * (opt_x**2 + opt_y**2)
    )

    # hydrodynamics
    c_hst = _cut(read_wamit_hst(pot.with_suffix(".hst"), rho=rho, g=g, ulen=ulen))
    w1 = read_wamit_1(pot.with_suffix(".1"), rho=rho, ulen=ulen)
    a_w = w1["A"][:, list(HULL_INDEX)][:, :, list(HULL_INDEX)]
    b_w = w1["B"][:, list(HULL_INDEX)][:, :, list(HULL_INDEX)]
    ainf, a0 = _cut(w1["Ainf"]), _cut(w1["A0"])
    w3 = read_wamit_3(pot.with_suffix(".3"), rho=rho, g=g, ulen=ulen, heading=heading)
    exc = w3["X"][:, list(HULL_INDEX)]
    qtf_file = pot.with_suffix(".12d")
    diff_qtf = int(hd.get("DiffQTF", 0))
    if diff_qtf == 12 and qtf_file.is_file():
        w12 = read_wamit_12d(qtf_file, rho=rho, g=g, ulen=ulen, heading=heading)
        qtf_omega, qtf = w12["omega"], w12["T"][:, :, list(HULL_INDEX)]
    else:
        logger.warning("no difference-frequency QTF used (DiffQTF = %s)", diff_qtf)
        qtf_omega, qtf = np.array([0.0, 1.0]), np.zeros((2, 2, 3), complex)
    c_grav = np.zeros((3, 3))
    c_grav[2, 2] = -g * sz
    bquad = _cut(hd["AddBQuad"])
    blin = _cut(hd["AddBLin"])
    clin = _cut(hd["AddCLin"])
    f0 = np.asarray(hd["AddF0"], float)[list(HULL_INDEX)]

    # mooring and equilibrium
    ms = mooring_system(deck["moordyn_file"], depth)
    q0 = static_equilibrium(
        ms,
        c_hst=c_hst + clin,
        buoyancy=rho * g * vol0 + f0[1],
        weight=total_mass * g,
        first_moment_x=sx,
        first_moment_z=sz,
        g=g,
    )
    f_moor0, tension0 = _mooring_state(ms, q0)
    k_moor = mooring_stiffness(ms, q0)
    k_hull = c_hst + c_grav + k_moor + clin
    logger.info(
        "equilibrium surge %.3f m, heave %.3f m, pitch %.3f deg",
        q0[0],
        q0[1],
        np.rad2deg(q0[2]),
    )

    # radiation memory
    a_r, b_r, c_r = radiation_state_space(
        w1["omega"],
        b_w,
        dt=radiation_dt,
        tmax=radiation_tmax,
        heave_order=heave_states,
        surge_pitch_order=surge_pitch_states,
    )
    fit_err = radiation_fit_error(w1["omega"], a_w, b_w, ainf, (a_r, b_r, c_r))
    poles = np.linalg.eigvals(a_r)
    if np.max(poles.real) >= 0:
        raise DeckError(f"radiation fit unstable (pole {poles[np.argmax(poles.real)]})")

    # tower-base moment terms (masses above the tower base)
    h_b = mp["tower_base_height"]
    above = pts["z"] >= h_b - 1e-9
    above[0] = False  # the platform
    ma, xa, za = pts["m"][above], pts["x"][above], pts["z"][above]
    twr_s = float((ma * (za - h_b)).sum())
    twr_sx = float((ma * xa).sum())
    twr_j = float((ma * ((za - h_b) * za + xa**2)).sum())

    periods_qs = natural_periods(m_rb, k_hull, w1["omega"], a_w)
    if mooring_dynamics == "moordyn":
        amps = np.array(mooring_amplitudes, float) * np.array([1.0, 1.0, np.pi / 180])
        forcing = np.array([periods_qs[2], periods_qs[1], periods_qs[2]])
        logger.info(
            "identifying mooring-line dynamics with MoorDyn (periods %s s)", forcing
        )
        ident = identify_mooring_dynamics(
            deck["moordyn_file"],
            q0=q0,
            k_static=k_moor,
            periods=forcing,
            amplitudes=amps,
            cycles=mooring_cycles,
        )
        m_add, b_add, m_resid = ident["added_mass"], ident["damping"], ident["residual"]
        source = (
            f"MoorDyn forced fairlead motion: surge and pitch at {forcing[0]:.2f} s, heave "
            f"at {forcing[1]:.2f} s, amplitudes {tuple(mooring_amplitudes)} (m, m, deg), "
            f"{mooring_cycles} cycles"
        )
    elif mooring_dynamics == "none":
        m_add, b_add, m_resid = np.zeros((3, 3)), np.zeros((3, 3)), np.zeros(3)
        forcing = np.zeros(3)
        source = "none (quasi-static mooring)"
    else:
        raise ValueError(
            f"mooring_dynamics must be 'moordyn' or 'none', got {mooring_dynamics!r}"
        )
    periods_locked = natural_periods(m_rb + m_add, k_hull, w1["omega"], a_w)

    nr = a_r.shape[0]
    line = np.arange(1, tension0.size + 1)
    ds = xr.Dataset(
        {
            "mass_matrix": _mat(
                m_rb, "SI", "rigid-body mass matrix about the PRP (TMDs locked)"
            ),
            "added_mass_inf": _mat(ainf, "SI", "infinite-frequency added mass"),
            "added_mass_zero": _mat(a0, "SI", "zero-frequency added mass"),
            "hydrostatic_stiffness": _mat(c_hst, "SI", "WAMIT hydrostatic restoring"),
            "gravity_stiffness": _mat(c_grav, "SI", "gravity restoring -g sum(m z)"),
            "mooring_stiffness": _mat(
                k_moor, "SI", "MoorPy mooring stiffness at equilibrium"
            ),
            "additional_stiffness": _mat(clin, "SI", "HydroDyn AddCLin"),
            "restoring_stiffness": _mat(
                k_hull, "SI", "total linear restoring of the hull"
            ),
            "linear_damping": _mat(blin, "SI", "HydroDyn AddBLin"),
            "quadratic_damping": _mat(bquad, "SI", "HydroDyn AddBQuad"),
            "mooring_added_mass": _mat(m_add, "SI", "mooring-line added inertia"),
            "mooring_damping": _mat(b_add, "SI", "mooring-line linear damping"),
            "radiation_fit_error": _mat(
                fit_err, "1", "max error of the radiation fit in band"
            ),
            "added_mass": (
                ("wamit_omega", "dof", "dof2"),
                a_w,
                {"units": "SI", "long_name": "WAMIT added mass A(w)"},
            ),
            "radiation_damping": (
                ("wamit_omega", "dof", "dof2"),
                b_w,
                {"units": "SI", "long_name": "WAMIT radiation damping B(w)"},
            ),
            "excitation_re": (
                ("excitation_omega", "dof"),
                exc.real,
                {
                    "units": "SI",
                    "long_name": "first-order excitation per unit amplitude, real part",
                },
            ),
            "excitation_im": (
                ("excitation_omega", "dof"),
                exc.imag,
                {
                    "units": "SI",
                    "long_name": "first-order excitation per unit "
                    "amplitude, imaginary part",
                },
            ),
            "qtf_re": (
                ("qtf_omega1", "qtf_omega2", "dof"),
                qtf.real,
                {"units": "SI", "long_name": "difference-frequency QTF, real part"},
            ),
            "qtf_im": (
                ("qtf_omega1", "qtf_omega2", "dof"),
                qtf.imag,
                {
                    "units": "SI",
                    "long_name": "difference-frequency QTF, imaginary part",
                },
            ),
            "radiation_A": (
                ("rad_state", "rad_state2"),
                a_r,
                {"units": "s-1", "long_name": "radiation memory state matrix"},
            ),
            "radiation_B": (
                ("rad_state", "dof"),
                b_r,
                {"units": "SI", "long_name": "radiation memory input matrix"},
            ),
            "radiation_C": (
                ("dof", "rad_state"),
                c_r,
                {"units": "SI", "long_name": "radiation memory output matrix"},
            ),
            "equilibrium": (
                "dof",
                q0,
                {
                    "units": "m or rad",
                    "long_name": "static equilibrium (surge, heave, pitch)",
                },
            ),
            "equilibrium_tension": (
                "line",
                tension0,
                {"units": "N", "long_name": "fairlead tension at rest"},
            ),
            "natural_period_quasistatic": (
                "dof",
                periods_qs,
                {
                    "units": "s",
                    "long_name": "natural period, TMDs locked, no line dynamics",
                },
            ),
            "mooring_fit_residual": (
                "dof",
                m_resid,
                {"units": "1", "long_name": "rms residual of the MoorDyn harmonic fit"},
            ),
            "mooring_forcing_period": (
                "dof",
                forcing,
                {"units": "s", "long_name": "period of the MoorDyn forced-motion run"},
            ),
            "natural_period_locked": (
                "dof",
                periods_locked,
                {"units": "s", "long_name": "natural period, TMDs locked"},
            ),
            "tmd_x": ("tmd", pos[:, 0], {"units": "m", "long_name": "TMD x position"}),
            "tmd_y": ("tmd", pos[:, 1], {"units": "m", "long_name": "TMD y position"}),
            "tmd_z": ("tmd", pos[:, 2], {"units": "m", "long_name": "TMD z position"}),
            "tmd_mass": (
                "tmd",
                np.full(3, m_t),
                {"units": "kg", "long_name": "TMD mass"},
            ),
        },
        coords={
            "dof": list(DOFS),
            "dof2": list(DOFS),
            "tmd": np.array([1, 2, 3]),
            "line": line,
            "wamit_omega": (
                "wamit_omega",
                w1["omega"],
                {"units": "rad s-1", "long_name": "WAMIT radiation frequency"},
            ),
            "excitation_omega": (
                "excitation_omega",
                w3["omega"],
                {"units": "rad s-1", "long_name": "WAMIT excitation frequency"},
            ),
            "qtf_omega1": (
                "qtf_omega1",
                qtf_omega,
                {"units": "rad s-1", "long_name": "QTF first frequency"},
            ),
            "qtf_omega2": (
                "qtf_omega2",
                qtf_omega,
                {"units": "rad s-1", "long_name": "QTF second frequency"},
            ),
            "rad_state": (
                "rad_state",
                np.arange(nr),
                {"units": "1", "long_name": "radiation state index"},
            ),
            "rad_state2": (
                "rad_state2",
                np.arange(nr),
                {"units": "1", "long_name": "radiation state index"},
            ),
        },
    )
    scalars = {
        "total_mass": (total_mass, "kg", "total mass of the ElastoDyn model"),
        "first_moment_x": (sx, "kg m", "sum(m x) of all masses"),
        "first_moment_z": (sz, "kg m", "sum(m z) of all masses"),
        "buoyancy": (rho * g * vol0, "N", "buoyancy rho g V0 at rest"),
        "weight": (total_mass * g, "N", "total weight"),
        "mooring_vertical_force": (
            float(f_moor0[1]),
            "N",
            "mooring vertical force at rest",
        ),
        "water_density": (rho, "kg m-3", "water density WtrDens"),
        "gravity": (g, "m s-2", "gravity of the deck"),
        "water_depth": (depth, "m", "water depth WtrDpth"),
        "tower_base_height": (h_b, "m", "TowerBsHt"),
        "twr_S": (twr_s, "kg m", "sum m (z - z_base) above the tower base"),
        "twr_Sx": (twr_sx, "kg m", "sum m x above the tower base"),
        "twr_J": (twr_j, "kg m2", "sum m ((z - z_base) z + x^2) above the tower base"),
        "diff_cutoff_high": (
            float(ss.get("WvHiCOffD", 0.0)),
            "rad s-1",
            "upper difference-frequency cut-off WvHiCOffD",
        ),
        "diff_cutoff_low": (
            float(ss.get("WvLowCOffD", 0.0)),
            "rad s-1",
            "lower difference-frequency cut-off WvLowCOffD",
        ),
        "optionA_PtfmMass": (
            opt_m,
            "kg",
            "ElastoDyn PtfmMass with the TMD mass removed",
        ),
        "optionA_PtfmCMxt": (
            opt_x,
            "m",
            "ElastoDyn PtfmCMxt with the TMD mass removed",
        ),
        "optionA_PtfmCMzt": (
            opt_z,
            "m",
            "ElastoDyn PtfmCMzt with the TMD mass removed",
        ),
        "optionA_PtfmRIner": (
            ixx,
            "kg m2",
            "ElastoDyn PtfmRIner with the TMD mass removed",
        ),
        "optionA_PtfmPIner": (
            iyy,
            "kg m2",
            "ElastoDyn PtfmPIner with the TMD mass removed",
        ),
        "optionA_PtfmYIner": (
            izz,
            "kg m2",
            "ElastoDyn PtfmYIner with the TMD mass removed",
        ),
    }
    for name, (v, units, long_name) in scalars.items():
        ds[name] = ((), float(v), {"units": units, "long_name": long_name})
    for part, (m, x, z) in mp["parts"].items():
        ds[f"part_mass_{part}"] = (
            (),
            m,
            {"units": "kg", "long_name": f"mass of the {part}"},
        )
        ds[f"part_x_{part}"] = (
            (),
            x,
            {"units": "m", "long_name": f"x of the {part} CM"},
        )
        ds[f"part_z_{part}"] = (
            (),
            z,
            {"units": "m", "long_name": f"z of the {part} CM"},
        )
    ds.attrs.update(
        {
            "title": "fowtwin surrogate model (surge, heave, pitch + three vertical hull TMDs)",
            "deck": str(folder.name),
            "wamit_root": pot.name,
            "wave_heading_deg": heading,
            "tmd_mass_bookkeeping": "option A: TMD mass taken out of the platform ballast",
            "radiation_fit": (
                f"ERA of the WAMIT IRF, dt {radiation_dt} s over {radiation_tmax} s, "
                f"heave {heave_states} + surge-pitch {surge_pitch_states} states"
            ),
            "mooring_dynamics_source": source,
            "build_mooring_dynamics": str(mooring_dynamics),
            "build_mooring_cycles": int(mooring_cycles),
            "build_radiation_dt": float(radiation_dt),
            "build_radiation_tmax": float(radiation_tmax),
            "build_heave_states": int(heave_states),
            "build_surge_pitch_states": int(surge_pitch_states),
            "builder_version": __version__,
        }
    )
    ds.attrs["model_hash"] = model_hash(ds)
    return ds


# --------------------------------------------------------------------------------------
# mooring-line dynamics identified with MoorDyn (forced fairlead motion)
# --------------------------------------------------------------------------------------
def _vessel_points(moordyn_file):
    """Body-fixed positions of the ``Vessel`` points of a MoorDyn file, in file order."""
    pts, in_points = [], False
    for line in (
        Path(moordyn_file).read_text(encoding="utf-8", errors="replace").splitlines()
    ):
        up = line.strip().upper()
        if up.startswith("---"):
            in_points = "POINT" in up or "CONNECTION" in up or "NODE" in up
            continue
        parts = line.split()
        if in_points and len(parts) >= 5 and parts[1].lower() in ("vessel", "coupled"):
            pts.append([float(parts[2]), float(parts[3]), float(parts[4])])
    if not pts:
        raise DeckError(f"{moordyn_file}: no Vessel points")
    return np.array(pts)


def identify_mooring_dynamics(
    moordyn_file, *, q0, k_static, periods, amplitudes, cycles=3, dt=0.05
):
    """Mooring-line inertia and damping from forced harmonic fairlead motion in MoorDyn.

    For each hull DOF j the fairleads follow ``q = q0 + e_j A_j sin(w_j t)`` (one ramped cycle,
    then ``cycles`` analysed cycles) and the hull force of the lines is fitted by
    ``F = F0 + a sin + b cos``. With ``F = -(K q + B q' + M q'')`` per unit motion:
    ``M_ij = (K_ij + a_i / A_j) / w_j^2`` (``K`` = the quasi-static MoorPy stiffness, so M
    also absorbs any MoorDyn-MoorPy stiffness difference) and ``B_ij = -b_i / (w_j A_j)``.

    Parameters
    ----------
    moordyn_file : path-like
        The deck's MoorDyn input (run by the ``moordyn`` package in a temporary folder).
    q0 : array (3,)
        Mean hull pose (surge [m], heave [m], pitch [rad]).
    k_static : array (3, 3)
        Quasi-static mooring stiffness at q0 [SI].
    periods, amplitudes : array (3,)
        Forcing period [s] and amplitude [m, m, rad] per DOF.
    cycles : int
        Analysed cycles per run.
    dt : float
        Coupling step [s] (MoorDyn sub-steps with its own dtM).

    Returns
    -------
    dict
        ``added_mass`` and ``damping`` (3, 3, symmetrised) [SI], ``residual`` (3,) (rms of the
        fit residual over the force amplitude of the forced DOF) [-].
    """
    import shutil
    import tempfile

    import moordyn

    fair = _vessel_points(moordyn_file)
    added = np.zeros((3, 3))
    damp = np.zeros((3, 3))
    resid = np.zeros(3)
    with tempfile.TemporaryDirectory(prefix="fowtwin-moordyn-") as tmp:
        inp = Path(tmp) / "mooring.dat"
        shutil.copy(moordyn_file, inp)
        for j in range(3):
            w = 2 * np.pi / float(periods[j])
            amp = float(amplitudes[j])
            t = np.arange(0.0, (cycles + 1) * float(periods[j]) + dt / 2, dt)
            ramp = np.where(
                t < periods[j], 0.5 * (1 - np.cos(np.pi * t / periods[j])), 1.0
            )
            dramp = np.where(
                t < periods[j],
                0.5 * np.pi / periods[j] * np.sin(np.pi * t / periods[j]),
                0.0,
            )
            s, c = np.sin(w * t), np.cos(w * t)
            q = np.tile(np.asarray(q0, float), (t.size, 1))
            v = np.zeros((t.size, 3))
            q[:, j] += amp * ramp * s
            v[:, j] = amp * (ramp * w * c + dramp * s)
            force = _run_moordyn(moordyn, inp, fair, q, v, t, dt)
            sel = t >= periods[j] - 1e-9
            basis = np.stack([np.ones(sel.sum()), s[sel], c[sel]], axis=1)
            coef, *_ = np.linalg.lstsq(basis, force[sel], rcond=None)
            fit = basis @ coef
            a, b = coef[1], coef[2]
            added[:, j] = (k_static[:, j] + a / amp) / w**2
            damp[:, j] = -b / (w * amp)
            scale = np.hypot(a[j], b[j])
            resid[j] = float(np.sqrt(np.mean((force[sel, j] - fit[:, j]) ** 2)) / scale)
    return {
        "added_mass": 0.5 * (added + added.T),
        "damping": 0.5 * (damp + damp.T),
        "residual": resid,
    }


def _run_moordyn(moordyn, inp, fair, q, v, t, dt):
    """Hull force (surge, heave, pitch about the moving PRP) of MoorDyn under rigid motion."""
    import os

    def fairleads(qq, vv):
        x = fair[:, 0] + qq[0] + fair[:, 2] * qq[2]
        z = fair[:, 2] + qq[1] - fair[:, 0] * qq[2]
        vx = np.full(len(fair), vv[0]) + fair[:, 2] * vv[2]
        vz = np.full(len(fair), vv[1]) - fair[:, 0] * vv[2]
        pos = np.stack([x, fair[:, 1], z], axis=1)
        vel = np.stack([vx, np.zeros(len(fair)), vz], axis=1)
        return pos, vel

    out = np.zeros((t.size, 3))
    devnull = os.open(os.devnull, os.O_WRONLY)
    saved = os.dup(1)
    os.dup2(devnull, 1)  # MoorDyn prints every step to stdout
    try:
        system = moordyn.Create(str(inp))
        pos, vel = fairleads(q[0], v[0])
        if moordyn.Init(system, pos.ravel().tolist(), vel.ravel().tolist()) != 0:
            raise DeckError(f"MoorDyn failed to initialise {inp}")
        for k in range(t.size):
            pos, vel = fairleads(q[k], v[k])
            f = np.asarray(
                moordyn.Step(
                    system, pos.ravel().tolist(), vel.ravel().tolist(), t[k], dt
                )
            ).reshape(-1, 3)
            rx = pos[:, 0] - q[k, 0]
            rz = pos[:, 2] - q[k, 1]
            out[k] = [f[:, 0].sum(), f[:, 2].sum(), (rz * f[:, 0] - rx * f[:, 2]).sum()]
        moordyn.Close(system)
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)
    return out
