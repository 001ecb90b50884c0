"""Figure of the detection stage: fig 6 of the reference study (see :mod:`fowtwin.plots`),
designed Tp against the estimated Te of each detector.

:func:`fig06_estimated_period` takes datasets and returns a Figure;
:func:`plot_estimated_period` is the workflow entry that reads the files and saves the PNG.
"""

from __future__ import annotations

import matplotlib.pyplot as plt

from fowtwin.detection import scheme_label
from fowtwin.io import read_dataset
from fowtwin.plots._common import save_figure

__all__ = [
    "fig06_estimated_period",
    "plot_estimated_period",
]

_STYLE = {"pssc": ":", "cssc": "-", "fssc": "--", "fssc_dswp": "-."}


def fig06_estimated_period(detections):
    """Fig. 6: designed Tp(t) and the estimated Te(t) of each detector (one test).

    Parameters
    ----------
    detections : sequence of xarray.Dataset
        :func:`fowtwin.detection.detection_dataset` outputs of one test.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    first = detections[0]
    t_h = first["time"].values / 3600.0
    axes[0].plot(t_h, first["Tp_target"], "k", lw=2, label="designed Tp")
    axes[1].plot(t_h, first["Hs_target"], "k", lw=2, label="designed Hs")
    for ds in detections:
        s = ds.attrs["scheme"]
        lab = f"{scheme_label(s)} (Obj {float(ds['detection_objective']):.3g})"
        th = ds["time"].values / 3600.0
        axes[0].plot(th, ds["Te_detected"], _STYLE.get(s, "-"), lw=1.2, label=lab)
        axes[1].plot(th, ds["Hs_detected"], _STYLE.get(s, "-"), lw=1.2, label=lab)
    axes[0].set_ylabel("period [s]")
    axes[1].set_ylabel("significant height [m]")
    axes[1].set_xlabel("time [h]")
    axes[0].set_title(
        f"estimated Te vs designed Tp, test {first.attrs.get('test', '')}"
    )
    for ax in axes:
        ax.legend(fontsize=7, loc="lower right")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def plot_estimated_period(paths, output):
    """Read detection datasets and save fig 6."""
    save_figure(fig06_estimated_period([read_dataset(p) for p in paths]), output)
