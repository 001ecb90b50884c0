"""Figures of the characterization stage: figs 12 (mooring offset test) and 13 (free decays)
of the reference study (see :mod:`fowtwin.plots`).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

__all__ = [
    "fig12_mooring_offset",
    "fig13_free_decay",
]


def fig12_mooring_offset(offset):
    """Fig. 12: fairlead tension of each line against the surge excursion.

    Parameters
    ----------
    offset : xarray.Dataset
        From :func:`fowtwin.characterization.mooring_offset_test`.
    """
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    x = offset["offset"].values
    names = {1: "line 1 (bow, upwind anchor)", 2: "line 2 (stern)", 3: "line 3 (stern)"}
    styles = {1: "-", 2: "--", 3: ":"}
    for line in offset["line"].values:
        t = offset["fairlead_tension"].sel(line=line).values / 1e6
        ax.plot(
            x, t, styles.get(int(line), "-"), label=names.get(int(line), f"line {line}")
        )
    ax.axvline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("surge excursion from rest [m]")
    ax.set_ylabel("fairlead tension [MN]")
    ax.set_title("Mooring offset test (quasi-static, MoorPy)")
    ax.legend()
    ax.grid(alpha=0.3)
    ax2.plot(x, offset["surge_force"].values / 1e6, "k-")
    ax2.set_xlabel("surge excursion from rest [m]")
    ax2.set_ylabel("mooring surge force [MN]")
    ax2.set_title("Restoring force")
    ax2.grid(alpha=0.3)
    return fig


def fig13_free_decay(decay):
    """Fig. 13: heave and pitch free decays (TMDs locked) and damping ratio vs amplitude.

    Parameters
    ----------
    decay : xarray.Dataset
        From :func:`fowtwin.characterization.free_decay_dataset`.
    """
    fig, axes = plt.subplots(2, 2, figsize=(11, 6), constrained_layout=True)
    t = decay["time"].values
    for row, (dof, var, unit) in enumerate(
        (("heave", "heave_decay", "m"), ("pitch", "pitch_decay", "deg"))
    ):
        ax = axes[row, 0]
        ax.plot(t, decay[var].values, "k-", lw=0.8)
        period = float(decay["period"].sel(dof=dof))
        ax.set_title(f"{dof} free decay, period {period:.2f} s")
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"{dof} [{unit}]")
        ax.grid(alpha=0.3)
        ax = axes[row, 1]
        amp = decay["decay_amplitude"].sel(dof=dof).values
        zeta = decay["decay_damping_ratio"].sel(dof=dof).values
        ok = np.isfinite(amp) & np.isfinite(zeta)
        ax.plot(amp[ok], 100 * zeta[ok], "o-", ms=3)
        ax.set_xlabel(f"cycle amplitude [{unit}]")
        ax.set_ylabel("damping ratio [% of critical]")
        ax.set_title(f"{dof}: damping against amplitude")
        ax.grid(alpha=0.3)
    return fig
