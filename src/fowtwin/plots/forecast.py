"""Figures of the forecast stage (not in the reference study): normalised RMS error of the
linear DSWP vs horizon per sea state, and the value of the forecast (sweep).

:func:`fig_forecast_error` and :func:`fig_forecast_value` take datasets and return Figures;
:func:`plot_forecast_error` reads the forecast files and saves the PNG.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from fowtwin.io import read_dataset
from fowtwin.plots._common import save_figure

__all__ = [
    "fig_forecast_error",
    "fig_forecast_value",
    "plot_forecast_error",
]


def fig_forecast_error(forecasts):
    """Normalised RMS error vs horizon per sea-state block, one panel per test.

    Parameters
    ----------
    forecasts : sequence of xarray.Dataset
        :func:`fowtwin.forecast.fssc.forecast_record` outputs (``block_nrms_error``,
        ``zone_max`` on ``sea_state``; attrs ``zone_max_s``, ``test``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = plt.subplots(
        1, len(forecasts), figsize=(4.5 * len(forecasts), 3.8), squeeze=False
    )
    for ax, ds in zip(axes[0], forecasts, strict=True):
        tau = ds["horizon"].values
        for i, ss in enumerate(ds["sea_state"].values):
            (line,) = ax.plot(tau, ds["block_nrms_error"].values[i], lw=1.2, label=ss)
            ax.axvline(float(ds["zone_max"].values[i]), color=line.get_color(), ls=":")
        ax.axvline(ds.attrs["zone_max_s"], color="k", ls="--", lw=1, label="cut (zone)")
        ax.axhline(0.1, color="0.5", lw=0.8)
        ax.set_xlabel("horizon τ [s]")
        ax.set_ylim(0, max(1.2, float(np.nanmax(ds["block_nrms_error"].values))))
        ax.set_title(
            f"test {ds.attrs.get('test', '')}: L = {ds.attrs['probe_distance_m']:.0f} m"
        )
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel("normalised RMS error [-]")
    fig.tight_layout()
    return fig


def plot_forecast_error(paths, output):
    """Read forecast records and save :func:`fig_forecast_error`."""
    save_figure(fig_forecast_error([read_dataset(p) for p in paths]), output)


def fig_forecast_value(table):
    """Weighted FSSC/CSSC ratio (Table 7 average) vs P3 and vs the probe distance.

    Parameters
    ----------
    table : pandas.DataFrame
        Columns ``distance_m``, ``P3``, ``forecast`` (designed | dswp) and ``ratio``
        (:func:`fowtwin.forecast.value.forecast_value_table`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = plt.subplots(1, 2, figsize=(9.5, 3.8), sharey=True)
    styles = {"designed": "--", "dswp": "-"}
    for (src, dist), g in table.groupby(["forecast", "distance_m"], sort=True):
        if src == "designed" and dist != table["distance_m"].min():
            continue  # the perfect forecast does not depend on the distance
        lab = "perfect" if src == "designed" else f"dswp, L = {dist:.0f} m"
        g = g.sort_values("P3")
        axes[0].plot(g["P3"], g["ratio"], styles[src], marker="o", label=lab)
    for (src, p3), g in table.groupby(["forecast", "P3"], sort=True):
        g = g.sort_values("distance_m")
        lab = f"{'perfect' if src == 'designed' else 'dswp'}, P3 = {p3:.0f} s"
        axes[1].plot(g["distance_m"], g["ratio"], styles[src], marker="o", label=lab)
    axes[0].set_xlabel("forecast horizon P3 [s]")
    axes[1].set_xlabel("probe distance L [m]")
    axes[0].set_ylabel("weighted FSSC/CSSC ratio (Table 7 average) [-]")
    for ax in axes:
        ax.axhline(1.0, color="0.5", lw=0.8)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("what the forecast is worth (below 1: FSSC better than CSSC)")
    fig.tight_layout()
    return fig
