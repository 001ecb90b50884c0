"""Mooring-line dynamics steps of the model build: still-water and in-wave line damping.

* :func:`line_dynamics`: the lines' inertia and damping from MoorDyn forced fairlead motion in
  still water at the quasi-static natural periods, and the natural periods with and without
  them (the build's sixth step);
* :func:`wave_line_damping`: the same identification with the wave-frequency hull motion of a
  reference sea superposed, stored as the in-wave damping increment that the surrogate's
  frequency domain interpolates with (issue #12).

Both run :func:`fowtwin.model.mooring.identify_mooring_dynamics`.

References
----------
.. [1] M. Hall and A. Goupee, "Validation of a lumped-mass mooring line model with DeepCwind
   semisubmersible model test data", Ocean Engineering 104, 590-603, 2015,
   doi:10.1016/j.oceaneng.2015.05.035 (MoorDyn).
"""

from __future__ import annotations

import logging

import numpy as np

from fowtwin.model.mooring import identify_mooring_dynamics
from fowtwin.model.radiation import natural_periods

__all__ = ["line_dynamics", "wave_line_damping"]

logger = logging.getLogger(__name__)


def line_dynamics(deck, mass, hydro, moor, *, mode, amplitudes, cycles, tower=None):
    """Mooring-line inertia and damping and the natural periods with and without them.

    Parameters
    ----------
    deck, mass, hydro, moor : dict
        Results of the earlier steps.
    mode : {"moordyn", "none"}
        Identify the line dynamics with MoorDyn forced fairlead motion at the quasi-static
        natural periods (:func:`fowtwin.model.mooring.identify_mooring_dynamics`), or none.
    amplitudes : (float, float, float)
        Forcing amplitudes surge [m], heave [m], pitch [deg].
    cycles : int
        Analysed cycles per identification run.
    tower : dict, optional
        :func:`fowtwin.model.build.tower_condensation` (its condensed mass and stiffness
        enter the periods).

    Returns
    -------
    dict
        ``periods_qs`` and ``periods_locked`` [s], ``added_mass``, ``damping`` (3, 3),
        ``residual`` (3,), ``forcing`` (3,) [s] and the ``source`` description.

    Raises
    ------
    ValueError
        For an unknown ``mode``.
    """
    m_rb, k_hull = mass["mass_matrix"], moor["k_hull"]
    if tower is not None:
        m_rb, k_hull = m_rb + tower["dM"], k_hull + tower["dK"]
    periods_qs = natural_periods(m_rb, k_hull, hydro["omega"], hydro["a_w"])
    if mode == "moordyn":
        amps = np.array(amplitudes, float) * np.array([1.0, 1.0, np.pi / 180])
        forcing = np.array([periods_qs[2], periods_qs[1], periods_qs[2]])
        logger.info(
            "identifying mooring-line dynamics with MoorDyn (periods %s s)", forcing
        )
        ident = identify_mooring_dynamics(
            deck["moordyn_file"],
            q0=moor["q0"],
            k_static=moor["k_moor"],
            periods=forcing,
            amplitudes=amps,
            cycles=cycles,
        )
        source = (
            f"MoorDyn forced fairlead motion: surge and pitch at {forcing[0]:.2f} s, heave "
            f"at {forcing[1]:.2f} s, amplitudes {tuple(amplitudes)} (m, m, deg), "
            f"{cycles} cycles"
        )
    elif mode == "none":
        ident = {
            "added_mass": np.zeros((3, 3)),
            "damping": np.zeros((3, 3)),
            "residual": np.zeros(3),
        }
        forcing = np.zeros(3)
        source = "none (quasi-static mooring)"
    else:
        raise ValueError(f"mooring_dynamics must be 'moordyn' or 'none', got {mode!r}")
    periods_locked = natural_periods(
        m_rb + ident["added_mass"], k_hull, hydro["omega"], hydro["a_w"]
    )
    return {
        **ident,
        "periods_qs": periods_qs,
        "periods_locked": periods_locked,
        "forcing": forcing,
        "source": source,
    }


def wave_line_damping(
    ds, deck, *, amplitudes, Hs, Tp, gamma, cycles=4, seed=0, n_components=400
):
    """Add the in-wave mooring-line damping to a model (surge and pitch; issue #12).

    The calm identification (:func:`line_dynamics`) forces the fairleads harmonically in
    still water. In waves the line drag also sees the wave-frequency fairlead motion, and
    the drag's equivalent linear damping of the slow motion grows with the total line
    velocity: MoorDyn driven with the model's own motion shows 3-4 times the calm pitch
    damping in SS3. This step repeats the surge and pitch identification with the
    first-order hull motion of a reference JONSWAP sea superposed (TMDs locked, the model's
    own RAO, random phases of ``seed``), the background's own force subtracted
    (:func:`fowtwin.model.mooring.identify_mooring_dynamics`), and stores the increment
    ``mooring_wave_damping`` over the calm damping, with the reference and calm rms
    fairlead velocities (``mooring_wave_velocity``, ``mooring_calm_velocity``) that
    :func:`fowtwin.engines.surrogate.frequency.line_damping_in_waves` interpolates with.

    Parameters
    ----------
    ds : xarray.Dataset
        The model from :func:`fowtwin.model.build.assemble_dataset` (calm line dynamics).
    deck : dict
        :func:`fowtwin.deck.read_deck` of the deck.
    amplitudes : (float, float, float)
        Forcing amplitudes surge [m], heave [m], pitch [deg] (as the calm identification).
    Hs, Tp, gamma : float
        Reference sea [m, s, -].
    cycles : int
        Analysed cycles per run.
    seed : int
        Phase seed.
    n_components : int
        Sinusoids of the reference sea (random frequencies in 0.04-0.3 Hz).

    Returns
    -------
    xarray.Dataset
        ``ds`` with the four new variables (:func:`fowtwin.model.build.build_model` then
        renews ``model_hash``).
    """
    from fowtwin.engines.surrogate import rao
    from fowtwin.model.mooring import _vessel_points, fairlead_velocity_rms
    from fowtwin.waves import jonswap

    rng = np.random.default_rng(seed)
    edges = np.linspace(0.04, 0.3, n_components + 1)
    f = rng.uniform(edges[:-1], edges[1:])
    amp = np.sqrt(2 * jonswap(f, Hs, Tp, gamma) * np.diff(edges))
    w = 2 * np.pi * f
    q_rao, _u = rao(w, np.full(3, 1.0e6), np.zeros(3), model=ds, locked=True)
    background = q_rao * (amp * np.exp(2j * np.pi * rng.uniform(size=f.size)))[:, None]
    fair = _vessel_points(deck["moordyn_file"])
    amps = np.array(amplitudes, float) * np.array([1.0, 1.0, np.pi / 180])
    periods = ds["mooring_forcing_period"].values
    logger.info(
        "identifying the in-wave mooring-line damping with MoorDyn (Hs %g m, Tp %g s)",
        Hs,
        Tp,
    )
    ident = identify_mooring_dynamics(
        deck["moordyn_file"],
        q0=ds["equilibrium"].values,
        k_static=ds["mooring_stiffness"].values,
        periods=periods,
        amplitudes=amps,
        cycles=cycles,
        background=(w, background),
        dofs=(0, 2),
    )
    vel = 1j * w[:, None] * background
    s_ref = fairlead_velocity_rms(
        fair, 0.5 * np.einsum("ki,kj->ij", vel, vel.conj()).real
    )
    # the calm identification's own velocity scale: its pitch forcing (the largest)
    v_c = np.zeros((3, 3))
    v_c[2, 2] = 0.5 * (amps[2] * 2 * np.pi / periods[2]) ** 2
    s_calm = fairlead_velocity_rms(fair, v_c)
    calm = ds["mooring_damping"].values
    sp = np.ix_([0, 2], [0, 2])
    increment = np.zeros((3, 3))
    increment[sp] = ident["damping"][sp] - calm[sp]
    out = ds.copy()
    mat = ("dof", "dof2")
    out["mooring_wave_damping"] = (mat, increment)
    out["mooring_wave_velocity"] = ((), float(s_ref))
    out["mooring_calm_velocity"] = ((), float(s_calm))
    out["fairlead_position"] = (("line", "xyz"), fair)
    out = out.assign_coords(xyz=["x", "y", "z"])
    out.attrs["mooring_waves_source"] = (
        f"MoorDyn forced surge/pitch at {periods[0]:.2f} s with the first-order motion of "
        f"JONSWAP Hs {Hs} m, Tp {Tp} s, gamma {gamma} superposed (seed {seed}), {cycles} "
        "cycles, background force subtracted"
    )
    for key, value in dict(Hs=Hs, Tp=Tp, gamma=gamma, cycles=cycles, seed=seed).items():
        out.attrs[f"build_mooring_waves_{key}"] = value
    return out
