"""Summary figure of a parameter sweep (``results/figures/sweep_{name}.png``); sweeps are not
part of the reference study.
"""

from __future__ import annotations

import itertools

import matplotlib.pyplot as plt
import numpy as np

__all__ = [
    "sweep_summary",
]


def sweep_summary(ds, *, summaries, title):
    """One panel per summary variable against the first swept parameter.

    Parameters
    ----------
    ds : xarray.Dataset
        Aggregated sweep dataset (:func:`fowtwin.sweeps.aggregate_points`).
    summaries : sequence of str
        Names of the summary variables to plot (``<var>_<statistic>``).
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        Grid sweeps: x = first parameter, one line per combination of the others; zip
        sweeps (dimension ``point``): one marker per point.
    """
    fig, axes = plt.subplots(
        1, len(summaries), figsize=(4.2 * len(summaries), 3.4), squeeze=False
    )
    for ax, name in zip(axes[0], summaries, strict=True):
        da = ds[name]
        if "point" in da.dims:
            x = np.arange(da.sizes["point"])
            ax.plot(x, da.values, "o-")
            ax.set_xticks(
                x, [str(p) for p in da["point"].values], rotation=30, ha="right"
            )
            ax.set_xlabel("sweep point")
        else:
            first, *others = da.dims
            combos = itertools.product(*(range(da.sizes[d]) for d in others))
            for combo in combos:
                sel = dict(zip(others, combo, strict=True))
                label = ", ".join(f"{d}={da[d].values[i]}" for d, i in sel.items())
                ax.plot(
                    da[first].values, da.isel(sel).values, "o-", label=label or None
                )
            units = da[first].attrs.get("units", "")
            ax.set_xlabel(f"{first} [{units}]" if units else first)
            if others:
                ax.legend(fontsize=7)
        ax.set_ylabel(f"{name} [{da.attrs.get('units', '')}]")
        ax.set_title(da.attrs.get("long_name", name), fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    return fig
