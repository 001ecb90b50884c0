"""Mass properties of the turbine and the TMD ballast booking ("option A").

* :func:`mass_properties`: point masses with ElastoDyn's own discretisation;
* :func:`rigid_body_matrix`: their mass matrix about the PRP in (surge, heave, pitch);
* :func:`tower_base_terms`: the mass moments above the tower base (tower-base bending moment);
* :func:`ballast_without_tmds`: the platform with the TMD masses taken out of its ballast, so
  that platform plus locked TMDs is exactly the base deck. The one booking of both engines: the
  surrogate's model stores it (``optionA_*``), the OpenFAST deck writer writes it into
  ElastoDyn.

References
----------
.. [1] J. M. Jonkman and M. L. Buhl Jr., "FAST User's Guide", NREL/EL-500-38230, 2005
   (ElastoDyn's structural model: tower and blade elements, point masses).
.. [2] E. Gaertner et al., "Definition of the IEA 15-Megawatt Offshore Reference Wind
   Turbine", NREL/TP-5000-75698, 2020.
"""

from __future__ import annotations

import numpy as np

from fowtwin.errors import DeckError

__all__ = [
    "BALLAST_KEYS",
    "ballast_without_tmds",
    "mass_properties",
    "rigid_body_matrix",
    "tower_base_terms",
]


#: ElastoDyn platform keys of :func:`ballast_without_tmds` stored in model.nc as
#: ``optionA_<key>`` (the y offset of the CM stays 0 by the layout's symmetry).
BALLAST_KEYS = (
    "PtfmMass",
    "PtfmCMxt",
    "PtfmCMzt",
    "PtfmRIner",
    "PtfmPIner",
    "PtfmYIner",
)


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
        # index ranges of the tower elements and of the rotor-nacelle assembly in points
        "groups": {"tower": (1, 1 + n_t), "rna": (1 + n_t, m.size)},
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


def tower_base_terms(points, tower_base_height):
    """Mass moments of the masses above the tower base (tower-base bending moment terms).

    Parameters
    ----------
    points : Mapping
        ``m`` [kg], ``x`` [m], ``z`` [m] of all point masses, platform first
        (:func:`mass_properties`).
    tower_base_height : float
        ``TowerBsHt`` z_b. [m]

    Returns
    -------
    dict
        ``twr_S`` = sum m (z - z_b) [kg m], ``twr_Sx`` = sum m x [kg m] and
        ``twr_J`` = sum m ((z - z_b) z + x^2) [kg m2], over the masses at or above z_b
        except the platform.
    """
    h_b = tower_base_height
    above = points["z"] >= h_b - 1e-9
    above[0] = False  # the platform
    ma, xa, za = points["m"][above], points["x"][above], points["z"][above]
    return {
        "twr_S": float((ma * (za - h_b)).sum()),
        "twr_Sx": float((ma * xa).sum()),
        "twr_J": float((ma * ((za - h_b) * za + xa**2)).sum()),
    }


def ballast_without_tmds(
    mass, cm, inertia, *, tmd_mass, positions, products=(0.0, 0.0, 0.0)
):
    """Platform mass properties with the TMD masses taken out of the ballast ("option A").

    The platform plus the (locked) TMDs keeps the base deck's mass, centre of mass and
    inertia, so the TMD-equipped model with rigid TMDs equals the deck (surrogate-design note
    §2, option A). The one booking of both engines: :func:`fowtwin.model.build.build_model`
    stores it as ``optionA_*`` and the OpenFAST deck writer writes it into ElastoDyn.

    Parameters
    ----------
    mass : float
        Base-deck platform mass ``PtfmMass``. [kg]
    cm : array-like, shape (3,)
        Platform centre of mass ``PtfmCMxt, PtfmCMyt, PtfmCMzt`` from the PRP. [m]
    inertia : array-like, shape (3,)
        ``PtfmRIner, PtfmPIner, PtfmYIner`` about the platform CM. [kg m2]
    tmd_mass : float
        Mass of each TMD. [kg]
    positions : array-like, shape (n, 3)
        At-rest TMD positions from the platform reference point. [m]
    products : array-like, shape (3,)
        ``PtfmXYIner, PtfmYZIner, PtfmXZIner`` of the deck (named in the error only). [kg m2]

    Returns
    -------
    dict
        ``PtfmMass`` [kg], ``PtfmCMxt/yt/zt`` [m], ``PtfmRIner/PIner/YIner`` [kg m2].

    Raises
    ------
    DeckError
        If the TMDs weigh as much as the platform, an inertia would not stay positive, or the
        layout would change the platform's products of inertia (ElastoDyn's cross terms are
        then no longer exact).

    Notes
    -----
    With n TMDs of mass m at p_i and the new platform mass M' = M - n m, the new centre of mass
    is c' = (M c - m sum p_i) / M'. The inertia about the PRP is conserved; about the new CM
    (parallel-axis theorem, for axis k with the other two axes a, b):
    I'_k = I_k + M (c_a^2 + c_b^2) - m sum (p_ia^2 + p_ib^2) - M' (c'_a^2 + c'_b^2), and the
    products about the PRP likewise, M c_a c_b = m sum p_ia p_ib + M' c'_a c'_b for an
    unchanged product about the CM.
    """
    p = np.asarray(positions, dtype=float)
    m_t, mass = float(tmd_mass), float(mass)
    c = [float(v) for v in cm]
    m_new = mass - len(p) * m_t
    if not m_new > 0:
        raise DeckError(
            f"tmd.mass = {m_t} kg x {len(p)} TMDs is not lighter than the platform ballast "
            f"(PtfmMass = {mass} kg); reduce tmd.mass"
        )
    # scalar arithmetic in this order keeps the surrogate's model.nc bit for bit
    c_new = [(mass * c[k] - m_t * p[:, k].sum()) / m_new for k in range(3)]
    out = {"PtfmMass": m_new}
    for k, axis in enumerate("xyz"):
        out[f"PtfmCM{axis}t"] = float(c_new[k])
    for k, name in enumerate(("PtfmRIner", "PtfmPIner", "PtfmYIner")):
        a, b = [j for j in range(3) if j != k]
        value = (
            float(inertia[k])
            + mass * (c[a] ** 2 + c[b] ** 2)
            - m_t * (p[:, a] ** 2 + p[:, b] ** 2).sum()
            - m_new * (c_new[a] ** 2 + c_new[b] ** 2)
        )
        out[name] = float(value)
        if not out[name] > 0:
            raise DeckError(
                f"{name} would become {out[name]:.4g} kg m2 after removing the TMDs"
            )
    scale = max(max(abs(float(v)) for v in inertia), 1.0)
    for (a, b), base in zip(((0, 1), (1, 2), (0, 2)), products, strict=True):
        change = (
            mass * c[a] * c[b]
            - m_t * np.sum(p[:, a] * p[:, b])
            - m_new * c_new[a] * c_new[b]
        )
        if abs(change) > 1e-9 * scale:
            raise DeckError(
                "the TMD layout changes the platform products of inertia (ElastoDyn cross "
                f"terms, base {base}); only layouts symmetric about the CM are supported"
            )
    return out


def tower_fore_aft_mode(ed, tower, props, *, g):
    """Generalised terms of ElastoDyn's first tower fore-aft mode on the floating hull.

    The mode ``phi(h) = sum_k c_k h^k`` (k = 2..6, ``TwFAM1Sh``, h = height fraction of the
    tower, phi(1) = 1) displaces a tower element horizontally by ``a = phi(h) q_t``; a
    rotor-nacelle point at (x, z) moves with the tower top and its slope ``phi'_t``:
    ``a = 1 + phi'_t (z - h_top)`` horizontally and ``b = -phi'_t x`` vertically (q_t = tower-top
    deflection [m]). Kinetic and potential energy give ([1]_, ElastoDyn's tower model)::

        m_qq = sum m (a^2 + b^2),  m_hq = sum m (a, b, z a - x b)   (surge, heave, pitch)
        k_qq = FAStTunr1 AdjFASt sum EI phi''^2 dl - g sum N phi'^2 dl   (P-delta, N = mass above)
        k_pitch,q = -g sum m a                                          (gravity of the tilt)

    and the tower-base moment gains ``-S_q q_t'' + G_q q_t`` with ``S_q = sum m ((z - z_b) a - x b)``
    and ``G_q = g sum m a``.

    Parameters
    ----------
    ed, tower : dict
        openfast_io ElastoDyn and ElastoDyn tower dictionaries.
    props : dict
        :func:`mass_properties` of the same deck.
    g : float
        Gravity [m s-2] (the ``.fst``'s ``Gravity``).

    Returns
    -------
    dict
        ``m_qq`` [kg], ``m_hq`` (3,) [kg, kg, kg m], ``k_qq`` [N m-1], ``k_hq`` (3,)
        [N m-1, N m-1, N rad-1], ``S_q`` [kg m], ``G_q`` [N], ``frequency_fixed`` (fixed-base
        frequency) [Hz].

    References
    ----------
    .. [1] Jonkman, J. M. (2007). Dynamics Modeling and Loads Analysis of an Offshore
       Floating Wind Turbine. NREL/TP-500-41958. doi:10.2172/921803
    """
    c = np.asarray(tower["TwFAM1Sh"], float)
    powers = np.arange(2, 2 + c.size)
    h_b, h_t = float(ed["TowerBsHt"]), float(ed["TowerHt"])
    length = h_t - h_b
    pts = props["points"]
    m, x, z = pts["m"], pts["x"], pts["z"]
    t0, t1 = props["groups"]["tower"]
    r0, r1 = props["groups"]["rna"]
    frac = (z[t0:t1] - h_b) / length
    phi = (c * frac[:, None] ** powers).sum(axis=1)
    dphi = (c * powers * frac[:, None] ** (powers - 1)).sum(axis=1) / length
    ddphi = (c * powers * (powers - 1) * frac[:, None] ** (powers - 2)).sum(axis=1)
    ddphi = ddphi / length**2
    slope_top = float((c * powers).sum() / length)
    a = np.zeros(m.size)
    b = np.zeros(m.size)
    a[t0:t1] = phi
    a[r0:r1] = 1.0 + slope_top * (z[r0:r1] - h_t)
    b[r0:r1] = -slope_top * x[r0:r1]
    dl = length / (t1 - t0)
    ei = np.interp(
        frac, np.asarray(tower["HtFract"], float), np.asarray(tower["TwFAStif"], float)
    )
    ei = ei * float(tower.get("AdjFASt", 1.0)) * float(tower.get("FAStTunr1", 1.0))
    m_tower = m[t0:t1]
    above = m[r0:r1].sum() + np.cumsum(m_tower[::-1])[::-1] - 0.5 * m_tower
    k_el = float((ei * ddphi**2).sum() * dl)
    k_pd = float(-g * (above * dphi**2).sum() * dl)
    m_qq = float((m * (a**2 + b**2)).sum())
    return {
        "m_qq": m_qq,
        "m_hq": np.array([(m * a).sum(), (m * b).sum(), (m * (z * a - x * b)).sum()]),
        "k_qq": k_el + k_pd,
        "k_elastic": k_el,
        "k_hq": np.array([0.0, 0.0, -g * (m * a).sum()]),
        "S_q": float((m * ((z - h_b) * a - x * b)).sum()),
        "G_q": float(g * (m * a).sum()),
        "frequency_fixed": float(np.sqrt((k_el + k_pd) / m_qq) / (2 * np.pi)),
    }


def tower_guyan(mode):
    """Quasi-static (Guyan) condensation of the tower mode into the hull DOFs.

    Far below the tower's own frequency (0.35 Hz fixed base, 0.52 Hz on the floater) the
    tower follows the hull quasi-statically, ``q_t = t . q`` with ``t = -k_hq / k_qq``; the
    condensed hull gains ``dM = m_hq t^T + t m_hq^T + m_qq t t^T`` and
    ``dK = -k_hq k_hq^T / k_qq`` (exact to O(w^2) of the dynamic condensation) [1]_.

    Parameters
    ----------
    mode : dict
        :func:`tower_fore_aft_mode`.

    Returns
    -------
    dict
        ``dM`` (3, 3), ``dK`` (3, 3) [SI], ``t`` (3,) tower-top deflection per hull DOF
        [m m-1, m rad-1].

    References
    ----------
    .. [1] Guyan, R. J. (1965). Reduction of stiffness and mass matrices. AIAA Journal 3(2),
       380. doi:10.2514/3.2874
    """
    t = -np.asarray(mode["k_hq"], float) / mode["k_qq"]
    m_hq = np.asarray(mode["m_hq"], float)
    dm = np.outer(m_hq, t) + np.outer(t, m_hq) + mode["m_qq"] * np.outer(t, t)
    dk = -np.outer(mode["k_hq"], mode["k_hq"]) / mode["k_qq"]
    return {"dM": dm, "dK": dk, "t": t}
