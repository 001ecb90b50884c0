"""Damping lookup table (paper: "Damping Coefficient Lookup Table Interpolation", eqs 8-9,
Table 4, fig. 8).

For each sea-state block a GA searches the TMD damping ratio ζ ∈ [0, 1] that minimises the
pitch response of the simplified model on a short wave region around the block's largest
wave, with the TMD stiffness fixed by the block's wave period (K = ω_e² m, eq. 8) and
C = 2ζ√(Km) (eq. 9).

* :func:`select_wave_region` picks the region: the zero up-crossing wave of height H_max,
  x_w waves centred on it, and a ramp-in of T_ramp before them.
* :func:`block_period` gives the block's T_e (zero up-crossing T1/3 of its train).
* :func:`lookup_table` assembles Te, ζ, K and C per sea state; :func:`interpolate_damping`
  reads C off the table for an estimated Te between the blocks.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from fowtwin.waves import significant_wave_statistics, zero_upcrossing_waves

__all__ = [
    "block_period",
    "interpolate_damping",
    "lookup_table",
    "select_wave_region",
]


def select_wave_region(elevation, time, *, n_waves, ramp_s):
    """The wave region of the lookup GA: x_w zero up-crossing waves around H_max plus a ramp.

    The study writes the region as H_max − x_w/2 − T_ramp < t < H_max + x_w/2, with x_w a
    number of waves ("the number of waves ... is kept the same (not necessarily the same
    duration)"). Our reading: take the zero up-crossing wave of largest height, the
    ⌊x_w/2⌋ waves before it and the waves after it up to x_w waves in all (the window is
    shifted, not shortened, where the record ends); the analysed part runs from the first of
    these waves' start crossing to the last one's end crossing, and the simulation starts
    T_ramp earlier (clipped at the record start) so transients die out before the analysis.

    Parameters
    ----------
    elevation : array-like, shape (n,)
        Wave elevation of the block. [m]
    time : array-like, shape (n,)
        Sample times. [s]
    n_waves : int
        x_w, number of waves analysed. [-]
    ramp_s : float
        T_ramp, simulated time before the analysed waves. [s]

    Returns
    -------
    dict
        ``start`` (simulation start), ``analysis_start``, ``end`` [s], ``hmax`` [m],
        ``hmax_time`` (crest time of the H_max wave) [s], ``first_wave``/``last_wave``
        (indices into the record's zero up-crossing waves) and ``n_waves``.

    Raises
    ------
    ValueError
        If the record holds fewer than ``n_waves`` complete waves.
    """
    waves = zero_upcrossing_waves(elevation, time)
    n = waves.sizes["wave"]
    if n < n_waves:
        raise ValueError(
            f"the record holds {n} complete waves, fewer than x_w = {n_waves}"
        )
    i_max = int(np.argmax(waves["height"].values))
    first = min(max(i_max - n_waves // 2, 0), n - n_waves)
    last = first + n_waves - 1
    t0 = float(np.asarray(time)[0])
    analysis_start = float(waves["start"].values[first])
    return {
        "start": max(t0, analysis_start - ramp_s),
        "analysis_start": analysis_start,
        "end": float(waves["end"].values[last]),
        "hmax": float(waves["height"].values[i_max]),
        "hmax_time": float(waves["crest_time"].values[i_max]),
        "first_wave": first,
        "last_wave": last,
        "n_waves": n_waves,
    }


def block_period(elevation, time):
    """T_e of a sea-state block: the zero up-crossing significant period T1/3. [s]

    The same statistic the detectors estimate (mean period of the highest third of waves), so
    the lookup's stiffness and the schedules' stiffness follow one definition.
    """
    w = zero_upcrossing_waves(elevation, time)
    return float(significant_wave_statistics(w["height"], w["period"])[1])


def lookup_table(sea_states, te, zeta, *, mass):
    """K and C per sea state from its T_e and optimal ζ (eqs 8-9).

    Parameters
    ----------
    sea_states : sequence of str
        Block names.
    te : array-like
        T_e per block. [s]
    zeta : array-like
        Optimal damping ratio per block (Table 4). [-]
    mass : float
        TMD mass m. [kg]

    Returns
    -------
    xarray.Dataset
        ``Te`` [s], ``zeta`` [-], ``stiffness`` [N m-1], ``damping`` [N s m-1] on ``sea_state``.
    """
    te = np.asarray(te, dtype=float)
    zeta = np.asarray(zeta, dtype=float)
    k = (2 * np.pi / te) ** 2 * mass
    c = 2 * zeta * np.sqrt(k * mass)
    return xr.Dataset(
        {
            "Te": ("sea_state", te),
            "zeta": ("sea_state", zeta),
            "stiffness": ("sea_state", k),
            "damping": ("sea_state", c),
        },
        coords={"sea_state": list(sea_states)},
        attrs={"tmd_mass_kg": float(mass)},
    )


def interpolate_damping(te, table):
    """C for estimated periods, interpolated linearly in T_e between the lookup's blocks.

    Outside the table's range the nearest block's C is held (no extrapolation).

    Parameters
    ----------
    te : array-like
        Estimated wave periods. [s]
    table : xarray.Dataset
        From :func:`lookup_table`.

    Returns
    -------
    numpy.ndarray
        Damping coefficient. [N s m-1]
    """
    order = np.argsort(table["Te"].values)
    return np.interp(
        np.asarray(te, dtype=float),
        table["Te"].values[order],
        table["damping"].values[order],
    )
