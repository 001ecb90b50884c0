"""Figures of the lookup stage: fig 8 of the reference study (see :mod:`fowtwin.plots`), the
region of x_w waves around H_max, and its ramp-in, in each block train; and the lookup GA's
fitness landscape (how flat or sharp each optimum of Table 4 is).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from fowtwin.lookup import select_wave_region

__all__ = [
    "fig08_wave_region",
    "lookup_landscape",
]


def lookup_landscape(table):
    """The lookup GA's evaluated ζ against fitness, relative to each block's best (in %).

    Parameters
    ----------
    table : xarray.Dataset
        The lookup (``landscape_zeta``, ``landscape_fitness`` on (sea_state, evaluation),
        ``zeta``, ``fitness``).
    """
    fig, ax = plt.subplots(figsize=(6.5, 4))
    for i, ss in enumerate(table["sea_state"].values):
        row = table.sel(sea_state=ss)
        z = row["landscape_zeta"].values
        f = row["landscape_fitness"].values
        ok = np.isfinite(z) & np.isfinite(f)
        best = float(row["fitness"])
        rel = 100.0 * (f[ok] / best - 1.0)
        ax.plot(z[ok], rel, "o-", ms=3, lw=0.8, color=f"C{i}", label=str(ss))
        ax.plot(float(row["zeta"]), 0.0, "*", ms=10, color=f"C{i}")
    ax.set_yscale(
        "symlog", linthresh=1.0
    )  # flat optima and stroke penalties in one view
    ax.set_xlabel("TMD damping ratio zeta [-]")
    ax.set_ylabel("fitness above the block's best [%] (log above 1 %)")
    ax.set_title("lookup GA: evaluated zeta (star: Table 4's optimum)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def fig08_wave_region(trains, *, n_waves, ramp_s):
    """Fig. 8: the region of x_w waves around H_max (and its ramp-in) in each block train."""
    fig, axes = plt.subplots(
        len(trains), 1, figsize=(9, 2.2 * len(trains)), squeeze=False
    )
    for ax, (name, ds) in zip(axes[:, 0], trains.items(), strict=True):
        t, eta = ds["time"].values, ds["Wave1Elev"].values
        reg = select_wave_region(eta, t, n_waves=n_waves, ramp_s=ramp_s)
        ax.plot(t / 60, eta, color="0.6", lw=0.4)
        ax.axvspan(
            reg["start"] / 60,
            reg["analysis_start"] / 60,
            color="C1",
            alpha=0.25,
            label=f"ramp-in T_ramp = {ramp_s:g} s",
        )
        ax.axvspan(
            reg["analysis_start"] / 60,
            reg["end"] / 60,
            color="C0",
            alpha=0.25,
            label=f"x_w = {n_waves} waves",
        )
        ax.axvline(
            reg["hmax_time"] / 60,
            color="C3",
            lw=1,
            label=f"H_max = {reg['hmax']:.1f} m",
        )
        ax.set_ylabel(f"{name}\nelevation [m]")
        ax.legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("time [min]")
    fig.tight_layout()
    return fig
