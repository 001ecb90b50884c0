"""Figures of the wave stage: figs 1-4 of the reference study (see :mod:`fowtwin.plots`):
duration error of eq. 2, Hs and Tp of short records against Table 1, the designed
sea-state-varying tests.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

__all__ = [
    "fig01_duration_error",
    "fig02_hs_short_reference",
    "fig03_tp_short_reference",
    "fig04_test_design",
]


def fig01_duration_error(conv):
    """Fig. 1: relative m0 error e(t) (eq. 2) against record length, one panel per sea state."""
    names = list(conv["sea_state"].values)
    fig, axes = plt.subplots(
        1, len(names), figsize=(3.2 * len(names), 3.2), sharey=True, squeeze=False
    )
    t_min = conv["record_length"].values / 60.0
    for ax, ss in zip(axes[0], names, strict=True):
        e = conv["relative_error"].sel(sea_state=ss)
        for seed in e["seed"].values:
            ax.plot(t_min, 100 * e.sel(seed=seed), lw=1, label=f"seed {seed}")
        ax.axhline(10, color="k", ls=":", lw=0.8)
        ax.axhline(-10, color="k", ls=":", lw=0.8)
        ax.axvline(60, color="grey", ls="--", lw=0.8)
        ax.set_title(ss)
        ax.set_xlabel("record length t [min]")
    axes[0, 0].set_ylabel("e(t) of m0 vs 3 h record [%]")
    axes[0, -1].legend(fontsize=7)
    fig.tight_layout()
    return fig


def _bars(conv, var, target, ylabel):
    names = list(conv["sea_state"].values)
    labels = list(conv["duration"].values)
    x = np.arange(len(names))
    fig, ax = plt.subplots(figsize=(5.5, 3.5))
    width = 0.35
    for j, lab in enumerate(labels):
        v = conv[var].sel(duration=lab)
        ax.bar(
            x + (j - 0.5) * width,
            v.mean("seed"),
            width,
            yerr=v.std("seed"),
            capsize=3,
            label=f"{lab} record (mean ± std over seeds)",
        )
    ax.plot(x, target, "k_", ms=20, mew=2, label="target (Table 1)")
    ax.set_xticks(x, names)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def fig02_hs_short_reference(conv, spectra):
    """Fig. 2: significant wave height of the 1 h and 3 h records against the target."""
    return _bars(
        conv,
        "Hs_estimated",
        spectra["Hs"].sel(sea_state=conv["sea_state"]).values,
        "Hs = 4 sqrt(m0) [m]",
    )


def fig03_tp_short_reference(conv, spectra):
    """Fig. 3: peak period of the 1 h and 3 h records against the target."""
    return _bars(
        conv,
        "Tp_estimated",
        spectra["Tp"].sel(sea_state=conv["sea_state"]).values,
        "Tp [s]",
    )


def fig04_test_design(tests):
    """Fig. 4: designed Hs(t) and Tp(t) of each test, over its wave elevation.

    Parameters
    ----------
    tests : dict
        Test name -> test dataset (``Wave1Elev``, ``Hs_target``, ``Tp_target``).
    """
    fig, axes = plt.subplots(
        len(tests), 1, figsize=(9, 3.0 * len(tests)), squeeze=False
    )
    for ax, (name, ds) in zip(axes[:, 0], tests.items(), strict=True):
        th = ds["time"].values / 3600.0
        ax.plot(th, ds["Wave1Elev"], color="0.55", lw=0.3, label="elevation [m]")
        ax.plot(th, ds["Hs_target"], color="C0", lw=2, label="Hs target [m]")
        ax.set_ylabel("elevation, Hs [m]")
        ax2 = ax.twinx()
        ax2.plot(th, ds["Tp_target"], color="C3", lw=2, label="Tp target [s]")
        ax2.set_ylabel("Tp [s]", color="C3")
        ax.set_title(f"test '{name}': " + " → ".join(map(str, ds["sea_state"].values)))
        ax.set_xlabel("time [h]")
        lines = ax.get_legend_handles_labels()
        lines2 = ax2.get_legend_handles_labels()
        ax.legend(
            lines[0] + lines2[0], lines[1] + lines2[1], fontsize=7, loc="upper left"
        )
    fig.tight_layout()
    return fig
