"""The surrogate's model dataset, assembled from the base deck (``results/model/surrogate.nc``).

:func:`build_model` runs six named steps: :func:`fowtwin.deck.read_deck` and
:func:`deck_environment` -> :func:`mass_and_ballast` -> :func:`hydrodynamics` ->
:func:`mooring_and_equilibrium` -> :func:`radiation_fit` ->
:func:`fowtwin.model.lines.line_dynamics` (then
:func:`~fowtwin.model.lines.wave_line_damping`) ->
:func:`assemble_dataset`. The dataset carries values only; ``fowtwin.io.write_dataset`` adds
each variable's ``units`` and ``long_name`` from the registry ``variables.yaml`` (which also
documents the unit convention of the mixed-DOF matrices).

References
----------
.. [1] The reference study, "Digital Twin Model Development for Mitigating Floating Offshore
   Wind Turbine Motions Due to Wave Actions": the numerical model of the 15 MW FOWT with hull
   TMDs.
.. [2] E. Gaertner et al., "Definition of the IEA 15-Megawatt Offshore Reference Wind
   Turbine", NREL/TP-5000-75698, 2020.
.. [3] C. Allen et al., "Definition of the UMaine VolturnUS-S Reference Platform Developed for
   the IEA Wind 15-Megawatt Offshore Reference Wind Turbine", NREL/TP-5000-76773, 2020.
.. [4] W. E. Cummins, "The impulse response function and ship motions", Schiffstechnik 9,
   pp. 101-109, 1962.
"""

from __future__ import annotations

import hashlib
import logging
from pathlib import Path

import numpy as np
import xarray as xr

from fowtwin import __version__
from fowtwin.deck import read_deck, read_stc_positions
from fowtwin.errors import DeckError
from fowtwin.model import DOFS, HULL_INDEX
from fowtwin.model.lines import line_dynamics, wave_line_damping
from fowtwin.model.mass import (
    BALLAST_KEYS,
    ballast_without_tmds,
    mass_properties,
    rigid_body_matrix,
    tower_base_terms,
    tower_fore_aft_mode,
    tower_guyan,
)
from fowtwin.model.mooring import (
    mooring_state,
    mooring_stiffness,
    mooring_system,
    static_equilibrium,
)
from fowtwin.model.radiation import (
    radiation_fit_error,
    radiation_state_space,
)
from fowtwin.model.wamit import (
    hull_block,
    read_wamit_1,
    read_wamit_3,
    read_wamit_12d,
    read_wamit_hst,
)

__all__ = [
    "assemble_dataset",
    "build_model",
    "deck_environment",
    "hydrodynamics",
    "mass_and_ballast",
    "model_hash",
    "mooring_and_equilibrium",
    "radiation_fit",
]

logger = logging.getLogger(__name__)

_HULL = list(HULL_INDEX)


def model_hash(ds):
    """SHA-256 (16 hex digits) of a model dataset's numeric content."""
    h = hashlib.sha256()
    for name in sorted(map(str, ds.data_vars)):
        h.update(name.encode())
        h.update(np.ascontiguousarray(ds[name].values, dtype=float).tobytes())
    return h.hexdigest()[:16]


def deck_environment(deck):
    """Water, gravity and WAMIT settings of a deck read by :func:`fowtwin.deck.read_deck`.

    Returns
    -------
    dict
        ``rho`` [kg m-3], ``g`` [m s-2], ``depth`` [m], ``ulen`` (``WAMITULEN``) [m],
        ``vol0`` (``PtfmVol0``) [m3], ``heading`` (``WaveDir``) [deg] and ``pot`` (the WAMIT
        root path), ``initial_pose`` (ElastoDyn's initial surge [m], heave [m], pitch [rad]).
    """
    fst, hd, ss = deck["fst"], deck["hydrodyn"], deck["seastate"]
    pot = Path(str(np.atleast_1d(hd["PotFile"])[0]).strip('"'))
    if not pot.is_absolute():
        pot = deck["deck_dir"] / pot
    logger.info("reading the deck %s (WAMIT root %s)", deck["deck_dir"], pot)
    return {
        "rho": float(fst["WtrDens"]),
        "g": float(fst["Gravity"]),
        "depth": float(fst["WtrDpth"]),
        "ulen": float(np.atleast_1d(hd["WAMITULEN"])[0]),
        "vol0": float(np.atleast_1d(hd["PtfmVol0"])[0]),
        "heading": float(ss.get("WaveDir", 0.0)),
        "pot": pot,
        # ElastoDyn's initial platform pose (where an OpenFAST run starts) [m, m, rad]
        "initial_pose": np.array(
            [
                float(deck["elastodyn"]["PtfmSurge"]),
                float(deck["elastodyn"]["PtfmHeave"]),
                np.deg2rad(float(deck["elastodyn"]["PtfmPitch"])),
            ]
        ),
    }


def mass_and_ballast(deck, *, tmd_mass, stc_files=None):
    """Mass matrix of the locked system, the TMDs and their ballast booking (option A).

    Parameters
    ----------
    deck : dict
        From :func:`fowtwin.deck.read_deck`.
    tmd_mass : float
        Mass of each hull TMD [kg].
    stc_files : sequence of path-like, optional
        StC files of the TMD positions (:func:`fowtwin.deck.read_stc_positions`).

    Returns
    -------
    dict
        ``parts``, ``mass_matrix`` (3, 3) [kg, kg m, kg m2], ``first_moment_x/z`` [kg m],
        ``total_mass`` [kg], ``tmd_positions`` (3, 3) [m], ``tmd_mass`` [kg], ``ballast``
        (:func:`fowtwin.model.mass.ballast_without_tmds`), ``tower_base_height`` [m] and the
        :func:`fowtwin.model.mass.tower_base_terms`.

    Raises
    ------
    DeckError
        If the StC files are unusable or the TMDs are not lighter than the platform.
    """
    ed = deck["elastodyn"]
    mp = mass_properties(ed, deck["tower"], deck["blade"])
    pts = mp["points"]
    pos = read_stc_positions(stc_files, deck["deck_dir"])
    p_m, p_x, p_z = mp["parts"]["platform"]
    ballast = ballast_without_tmds(
        p_m,
        (p_x, float(ed.get("PtfmCMyt", 0.0)), p_z),
        (
            mp["platform_roll_inertia"],
            mp["platform_inertia"],
            mp["platform_yaw_inertia"],
        ),
        tmd_mass=tmd_mass,
        positions=pos,
        products=tuple(
            float(ed.get(k, 0.0)) for k in ("PtfmXYIner", "PtfmYZIner", "PtfmXZIner")
        ),
    )
    h_b = mp["tower_base_height"]
    return {
        "parts": mp["parts"],
        "mass_matrix": rigid_body_matrix(
            pts["m"], pts["x"], pts["z"], mp["platform_inertia"]
        ),
        "first_moment_x": float((pts["m"] * pts["x"]).sum()),
        "first_moment_z": float((pts["m"] * pts["z"]).sum()),
        "total_mass": mp["total_mass"],
        "tmd_positions": pos,
        "tmd_mass": float(tmd_mass),
        "ballast": ballast,
        "tower_base_height": h_b,
        **tower_base_terms(pts, h_b),
    }


def hydrodynamics(deck, env):
    """Hull hydrodynamics: WAMIT coefficients and HydroDyn's additional terms.

    Parameters
    ----------
    deck : dict
        From :func:`fowtwin.deck.read_deck`.
    env : dict
        From :func:`deck_environment`.

    Returns
    -------
    dict
        On the hull DOFs: ``c_hst``, ``ainf``, ``a0``, ``blin``, ``bquad``, ``clin`` (3, 3);
        ``omega`` [rad s-1] with ``a_w``, ``b_w`` (n, 3, 3); ``exc_omega`` with ``exc``
        (n, 3) complex; ``qtf_omega`` with ``qtf`` (n, n, 3) complex (zeros without a
        difference-frequency QTF); ``f0`` (``AddF0``, 3); the SeaState difference-frequency
        cut-offs ``diff_cutoff_low/high`` [rad s-1].
    """
    hd, ss = deck["hydrodyn"], deck["seastate"]
    rho, g, ulen, pot = env["rho"], env["g"], env["ulen"], env["pot"]
    heading = env["heading"]
    w1 = read_wamit_1(pot.with_suffix(".1"), rho=rho, ulen=ulen)
    w3 = read_wamit_3(pot.with_suffix(".3"), rho=rho, g=g, ulen=ulen, heading=heading)
    qtf_file = pot.with_suffix(".12d")
    diff_qtf = int(hd.get("DiffQTF", 0))
    if diff_qtf == 12 and qtf_file.is_file():
        w12 = read_wamit_12d(qtf_file, rho=rho, g=g, ulen=ulen, heading=heading)
        qtf_omega, qtf = w12["omega"], w12["T"][:, :, _HULL]
    else:
        logger.warning("no difference-frequency QTF used (DiffQTF = %s)", diff_qtf)
        qtf_omega, qtf = np.array([0.0, 1.0]), np.zeros((2, 2, 3), complex)
    return {
        "c_hst": hull_block(
            read_wamit_hst(pot.with_suffix(".hst"), rho=rho, g=g, ulen=ulen)
        ),
        "omega": w1["omega"],
        "a_w": w1["A"][:, _HULL][:, :, _HULL],
        "b_w": w1["B"][:, _HULL][:, :, _HULL],
        "ainf": hull_block(w1["Ainf"]),
        "a0": hull_block(w1["A0"]),
        "exc_omega": w3["omega"],
        "exc": w3["X"][:, _HULL],
        "qtf_omega": qtf_omega,
        "qtf": qtf,
        "bquad": hull_block(hd["AddBQuad"]),
        "blin": hull_block(hd["AddBLin"]),
        "clin": hull_block(hd["AddCLin"]),
        "f0": np.asarray(hd["AddF0"], float)[_HULL],
        "diff_cutoff_high": float(ss.get("WvHiCOffD", 0.0)),
        "diff_cutoff_low": float(ss.get("WvLowCOffD", 0.0)),
    }


def mooring_and_equilibrium(deck, env, mass, hydro):
    """Static equilibrium with the nonlinear mooring and the linear restoring about it.

    Returns
    -------
    dict
        ``q0`` (surge [m], heave [m], pitch [rad]), ``f_moor0`` (mooring force at rest [N,
        N, N m]), ``tension0`` (fairlead tensions [N]), ``k_moor``, ``c_grav`` and the total
        ``k_hull`` = hydrostatic + gravity + mooring + AddCLin (3, 3).

    Raises
    ------
    DeckError
        If the equilibrium does not converge.
    """
    rho, g = env["rho"], env["g"]
    ms = mooring_system(deck["moordyn_file"], env["depth"])
    q0 = static_equilibrium(
        ms,
        c_hst=hydro["c_hst"] + hydro["clin"],
        buoyancy=rho * g * env["vol0"] + hydro["f0"][1],
        weight=mass["total_mass"] * g,
        first_moment_x=mass["first_moment_x"],
        first_moment_z=mass["first_moment_z"],
        g=g,
    )
    f_moor0, tension0 = mooring_state(ms, q0)
    k_moor = mooring_stiffness(ms, q0)
    c_grav = np.zeros((3, 3))
    c_grav[2, 2] = -g * mass["first_moment_z"]
    logger.info(
        "equilibrium surge %.3f m, heave %.3f m, pitch %.3f deg",
        q0[0],
        q0[1],
        np.rad2deg(q0[2]),
    )
    return {
        "q0": q0,
        "f_moor0": f_moor0,
        "tension0": tension0,
        "k_moor": k_moor,
        "c_grav": c_grav,
        "k_hull": hydro["c_hst"] + c_grav + k_moor + hydro["clin"],
    }


def radiation_fit(hydro, *, dt, tmax, heave_states, surge_pitch_states):
    """Radiation-memory state space (ERA) of the WAMIT damping and its fit error.

    Returns
    -------
    dict
        ``A``, ``B``, ``C`` of :func:`fowtwin.model.radiation.radiation_state_space` and
        ``error`` (3, 3) of :func:`fowtwin.model.radiation.radiation_fit_error`.

    Raises
    ------
    DeckError
        If the fitted state space is unstable.
    """
    a_r, b_r, c_r = radiation_state_space(
        hydro["omega"],
        hydro["b_w"],
        dt=dt,
        tmax=tmax,
        heave_order=heave_states,
        surge_pitch_order=surge_pitch_states,
    )
    fit_err = radiation_fit_error(
        hydro["omega"], hydro["a_w"], hydro["b_w"], hydro["ainf"], (a_r, b_r, c_r)
    )
    poles = np.linalg.eigvals(a_r)
    if np.max(poles.real) >= 0:
        raise DeckError(f"radiation fit unstable (pole {poles[np.argmax(poles.real)]})")
    return {"A": a_r, "B": b_r, "C": c_r, "error": fit_err}


def tower_condensation(deck, env, mass, *, mode):
    """The first tower fore-aft mode condensed into the hull DOFs, or a rigid tower.

    Parameters
    ----------
    deck, env, mass : dict
        Results of the earlier steps.
    mode : {"quasi_static", "rigid"}
        ``quasi_static``: ElastoDyn's mode 1 (:func:`fowtwin.model.mass.tower_fore_aft_mode`)
        condensed quasi-statically (:func:`fowtwin.model.mass.tower_guyan`); ``rigid``: none.

    Returns
    -------
    dict
        ``dM``, ``dK`` (3, 3), ``t`` (3,), ``S_q`` [kg m], ``G_q`` [N], ``frequency_fixed``
        [Hz] (nan when rigid).

    Raises
    ------
    ValueError
        For an unknown ``mode``.
    """
    if mode == "rigid":
        zero = np.zeros((3, 3))
        return {
            "dM": zero,
            "dK": zero,
            "t": np.zeros(3),
            "S_q": 0.0,
            "G_q": 0.0,
            "frequency_fixed": float("nan"),
        }
    if mode != "quasi_static":
        raise ValueError(
            f"tower_flexibility must be 'quasi_static' or 'rigid', got {mode!r}"
        )
    props = mass_properties(deck["elastodyn"], deck["tower"], deck["blade"])
    tm = tower_fore_aft_mode(deck["elastodyn"], deck["tower"], props, g=env["g"])
    return {**tower_guyan(tm), **{k: tm[k] for k in ("S_q", "G_q", "frequency_fixed")}}


def assemble_dataset(env, mass, hydro, moor, rad, lines, tower, *, attrs):
    """The model dataset from the step results (values only; attributes from the registry).

    Parameters
    ----------
    env, mass, hydro, moor, rad, lines : dict
        Results of :func:`deck_environment`, :func:`mass_and_ballast`,
        :func:`hydrodynamics`, :func:`mooring_and_equilibrium`, :func:`radiation_fit` and
        :func:`fowtwin.model.lines.line_dynamics`.
    tower : dict
        :func:`tower_condensation`.
    attrs : Mapping
        Global attributes (the build description); ``model_hash`` is added.

    Returns
    -------
    xarray.Dataset
    """
    mat = ("dof", "dof2")
    matrices = {
        "mass_matrix": mass["mass_matrix"],
        "added_mass_inf": hydro["ainf"],
        "added_mass_zero": hydro["a0"],
        "hydrostatic_stiffness": hydro["c_hst"],
        "gravity_stiffness": moor["c_grav"],
        "mooring_stiffness": moor["k_moor"],
        "additional_stiffness": hydro["clin"],
        "restoring_stiffness": moor["k_hull"],
        "linear_damping": hydro["blin"],
        "quadratic_damping": hydro["bquad"],
        "mooring_added_mass": lines["added_mass"],
        "mooring_damping": lines["damping"],
        "tower_mass_correction": tower["dM"],
        "tower_stiffness_correction": tower["dK"],
        "radiation_fit_error": rad["error"],
    }
    exc, qtf, pos = hydro["exc"], hydro["qtf"], mass["tmd_positions"]
    variables = {
        **{name: (mat, np.asarray(v, float)) for name, v in matrices.items()},
        "added_mass": (("wamit_omega", *mat), hydro["a_w"]),
        "radiation_damping": (("wamit_omega", *mat), hydro["b_w"]),
        "excitation_re": (("excitation_omega", "dof"), exc.real),
        "excitation_im": (("excitation_omega", "dof"), exc.imag),
        "qtf_re": (("qtf_omega1", "qtf_omega2", "dof"), qtf.real),
        "qtf_im": (("qtf_omega1", "qtf_omega2", "dof"), qtf.imag),
        "radiation_A": (("rad_state", "rad_state2"), rad["A"]),
        "radiation_B": (("rad_state", "dof"), rad["B"]),
        "radiation_C": (("dof", "rad_state"), rad["C"]),
        "equilibrium": ("dof", moor["q0"]),
        "deck_initial_pose": ("dof", env["initial_pose"]),
        "equilibrium_tension": ("line", moor["tension0"]),
        "natural_period_quasistatic": ("dof", lines["periods_qs"]),
        "mooring_fit_residual": ("dof", lines["residual"]),
        "mooring_forcing_period": ("dof", lines["forcing"]),
        "natural_period_locked": ("dof", lines["periods_locked"]),
        "tower_deflection": ("dof", tower["t"]),
        "tmd_x": ("tmd", pos[:, 0]),
        "tmd_y": ("tmd", pos[:, 1]),
        "tmd_z": ("tmd", pos[:, 2]),
        "tmd_mass": ("tmd", np.full(3, mass["tmd_mass"])),
    }
    nr = rad["A"].shape[0]
    ds = xr.Dataset(
        variables,
        coords={
            "dof": list(DOFS),
            "dof2": list(DOFS),
            "tmd": np.array([1, 2, 3]),
            "line": np.arange(1, moor["tension0"].size + 1),
            "wamit_omega": hydro["omega"],
            "excitation_omega": hydro["exc_omega"],
            "qtf_omega1": hydro["qtf_omega"],
            "qtf_omega2": hydro["qtf_omega"],
            "rad_state": np.arange(nr),
            "rad_state2": np.arange(nr),
        },
    )
    rho, g = env["rho"], env["g"]
    ballast = mass["ballast"]
    scalars = {
        "total_mass": mass["total_mass"],
        "first_moment_x": mass["first_moment_x"],
        "first_moment_z": mass["first_moment_z"],
        "buoyancy": rho * g * env["vol0"],
        "weight": mass["total_mass"] * g,
        "mooring_vertical_force": float(moor["f_moor0"][1]),
        "water_density": rho,
        "gravity": g,
        "water_depth": env["depth"],
        "tower_base_height": mass["tower_base_height"],
        "twr_S": mass["twr_S"],
        "twr_Sx": mass["twr_Sx"],
        "twr_J": mass["twr_J"],
        "twr_Sq": tower["S_q"],
        "twr_Gq": tower["G_q"],
        "tower_frequency_fixed_base": tower["frequency_fixed"],
        "diff_cutoff_high": hydro["diff_cutoff_high"],
        "diff_cutoff_low": hydro["diff_cutoff_low"],
        **{f"optionA_{key}": ballast[key] for key in BALLAST_KEYS},
    }
    for name, v in scalars.items():
        ds[name] = ((), float(v))
    for part, (m, x, z) in mass["parts"].items():
        ds[f"part_mass_{part}"] = ((), m)
        ds[f"part_x_{part}"] = ((), x)
        ds[f"part_z_{part}"] = ((), z)
    ds.attrs.update(attrs)
    ds.attrs["model_hash"] = model_hash(ds)
    return ds


def build_model(
    deck_dir=None,
    *,
    tmd_mass,
    stc_files=None,
    radiation_dt=0.2,
    radiation_tmax=60.0,
    heave_states=8,
    surge_pitch_states=20,
    mooring_dynamics="moordyn",
    mooring_amplitudes=(2.0, 1.0, 1.5),
    mooring_cycles=2,
    mooring_waves=None,
    tower_flexibility="rigid",
):
    """Build the surrogate model dataset from an OpenFAST deck.

    Parameters
    ----------
    deck_dir : path-like, optional
        Deck folder; ``None`` = rosco's IEA-15-240-RWT-UMaineSemi deck.
    tmd_mass : float
        Mass of each hull TMD [kg] (config ``tmd.mass``); taken out of the platform ballast
        (option A, :func:`fowtwin.model.mass.ballast_without_tmds`).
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
        natural periods (:func:`fowtwin.model.mooring.identify_mooring_dynamics`), or none
        (quasi-static mooring).
    mooring_amplitudes : (float, float, float)
        Forcing amplitudes of the identification: surge [m], heave [m], pitch [deg].
    mooring_cycles : int
        Analysed cycles per identification run.
    mooring_waves : Mapping, optional
        Reference sea and settings of the in-wave line damping
        (:func:`fowtwin.model.lines.wave_line_damping`:
        ``Hs``, ``Tp``, ``gamma``, ``cycles``, ``seed``); ``None`` = calm only.
    tower_flexibility : {"rigid", "quasi_static"}
        The first tower fore-aft mode condensed into the hull (:func:`tower_condensation`).

    Returns
    -------
    xarray.Dataset
        The model (see :mod:`fowtwin.model`); attrs carry ``model_hash``.

    Raises
    ------
    DeckError
        If the deck cannot be read, or the TMD mass exceeds the platform mass.
    ValueError
        For an unknown ``mooring_dynamics``.
    """
    deck = read_deck(deck_dir)
    env = deck_environment(deck)
    mass = mass_and_ballast(deck, tmd_mass=tmd_mass, stc_files=stc_files)
    hydro = hydrodynamics(deck, env)
    moor = mooring_and_equilibrium(deck, env, mass, hydro)
    rad = radiation_fit(
        hydro,
        dt=radiation_dt,
        tmax=radiation_tmax,
        heave_states=heave_states,
        surge_pitch_states=surge_pitch_states,
    )
    tower = tower_condensation(deck, env, mass, mode=tower_flexibility)
    lines = line_dynamics(
        deck,
        mass,
        hydro,
        moor,
        mode=mooring_dynamics,
        amplitudes=mooring_amplitudes,
        cycles=mooring_cycles,
        tower=tower,
    )
    attrs = {
        "title": "fowtwin surrogate model (surge, heave, pitch + three vertical hull TMDs)",
        "deck": str(deck["deck_dir"].name),
        "wamit_root": env["pot"].name,
        "wave_heading_deg": env["heading"],
        "tmd_mass_bookkeeping": "option A: TMD mass taken out of the platform ballast",
        "radiation_fit": (
            f"ERA of the WAMIT IRF, dt {radiation_dt} s over {radiation_tmax} s, "
            f"heave {heave_states} + surge-pitch {surge_pitch_states} states"
        ),
        "mooring_dynamics_source": lines["source"],
        "build_mooring_dynamics": str(mooring_dynamics),
        "build_mooring_cycles": int(mooring_cycles),
        "build_tower_flexibility": str(tower_flexibility),
        "build_radiation_dt": float(radiation_dt),
        "build_radiation_tmax": float(radiation_tmax),
        "build_heave_states": int(heave_states),
        "build_surge_pitch_states": int(surge_pitch_states),
        "builder_version": __version__,
    }
    ds = assemble_dataset(env, mass, hydro, moor, rad, lines, tower, attrs=attrs)
    if mooring_waves is not None and mooring_dynamics == "moordyn":
        ds = wave_line_damping(
            ds, deck, amplitudes=mooring_amplitudes, **dict(mooring_waves)
        )
        ds.attrs["model_hash"] = model_hash(ds)
    return ds
