"""Figure of the lookup stage: fig 8 of the reference study (see :mod:`fowtwin.plots`), the
region of x_w waves around H_max, and its ramp-in, in each block train.
"""

from __future__ import annotations

import matplotlib.pyplot as plt

from fowtwin.lookup import select_wave_region

__all__ = [
    "fig08_wave_region",
]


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
