"""Figures of the post-processing stage: figs 14-18 of the reference study (see
:mod:`fowtwin.plots`): a response split by sea-state block, RAOs, bin-area ratios against
the fixed TMDs, wave steepness, FSSC against CSSC.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from fowtwin.plots._common import dof_label
from fowtwin.postpro import split_by_block

__all__ = [
    "fig14_split_response",
    "fig15_rao",
    "fig16_ratio_vs_fixed",
    "fig17_steepness",
    "fig18_fssc_vs_cssc",
]


def fig14_split_response(run, test, *, dofs=("PtfmHeave", "PtfmPitch", "TwrBsMyt")):
    """Fig. 14: a response split by sea-state block (the parts add up to the whole)."""
    t = run["time"].values
    weight = test["block_weight"].interp(time=t)
    weight = weight / weight.sum("sea_state")
    fig, axes = plt.subplots(
        len(dofs), 1, figsize=(9, 2.4 * len(dofs)), sharex=True, squeeze=False
    )
    for ax, dof in zip(axes[:, 0], dofs, strict=True):
        parts = split_by_block(run[dof], weight)
        ax.plot(t / 3600, run[dof], color="k", lw=0.4, label="total")
        for ss in parts["sea_state"].values:
            ax.plot(t / 3600, parts.sel(sea_state=ss), lw=0.4, label=str(ss))
        name, unit = dof_label(dof)
        ax.set_ylabel(f"{name} [{unit}]")
    axes[0, 0].legend(ncol=5, fontsize=7, loc="upper left")
    axes[-1, 0].set_xlabel("time [h]")
    fig.suptitle(
        f"response of the '{run.attrs.get('controller', 'fixed')}' case split by sea state"
    )
    fig.tight_layout()
    return fig


def fig15_rao(resp, *, controller="fixed"):
    """Fig. 15: RAO per block where the wave PSD exceeds the 5 % threshold, against period."""
    dofs = list(resp["dof"].values)
    fig, axes = plt.subplots(1, len(dofs), figsize=(4 * len(dofs), 3.4), squeeze=False)
    with np.errstate(divide="ignore"):
        period = 1.0 / resp["frequency"].values
    for ax, dof in zip(axes[0], dofs, strict=True):
        rao = resp[f"rao_{dof}"].sel(controller=controller)
        for ss in resp["sea_state"].values:
            ax.plot(period, rao.sel(sea_state=ss), label=str(ss))
        name, _ = dof_label(dof)
        ax.set_title(name)
        ax.set_xlabel("period [s]")
        ax.set_ylabel(f"RAO [{rao.attrs['units']}]")
        ax.set_xlim(2, 25)
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(
        f"RAO at or above {resp.attrs['threshold']:.0%} input threshold ({controller})"
    )
    fig.tight_layout()
    return fig


def _ratio_axes(resp, comparisons, title):
    dofs = list(resp["dof"].values)
    fig, axes = plt.subplots(
        len(comparisons),
        len(dofs),
        figsize=(4 * len(dofs), 3 * len(comparisons)),
        squeeze=False,
        sharex=True,
    )
    period = resp["bin_period"].values
    for i, comp in enumerate(comparisons):
        for j, dof in enumerate(dofs):
            ax = axes[i, j]
            r = resp["bin_ratio"].sel(comparison=comp, dof=dof)
            for ss in resp["sea_state"].values:
                ax.plot(period, r.sel(sea_state=ss), "o-", ms=3, lw=1, label=str(ss))
            ax.axhline(1.0, color="k", lw=0.8)
            name, _ = dof_label(dof)
            ax.set_title(f"{name}: {comp}")
            ax.set_ylabel("dA1/dA2 [-]")
            ax.set_xlim(2, 25)
    for ax in axes[-1]:
        ax.set_xlabel("period [s]")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def fig16_ratio_vs_fixed(resp):
    """Fig. 16: bin-area ratios of CSSC and FSSC to the fixed TMDs, per block's valid band."""
    comps = [c for c in ("cssc/fixed", "fssc/fixed") if c in resp["comparison"].values]
    return _ratio_axes(
        resp, comps, "response of CSSC and FSSC v. fixed (below 1: better)"
    )


def fig17_steepness(steep):
    """Fig. 17: steepness of zero-crossed waves with moving average; H-T 2nd-order fit."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.6))
    a.plot(
        steep["start"] / 3600, steep["steepness"], ".", ms=2, color="0.6", label="waves"
    )
    a.plot(
        steep["start"] / 3600,
        steep["steepness_mean"],
        color="C3",
        label="moving average",
    )
    a.set_xlabel("time [h]")
    a.set_ylabel("steepness H/L [-]")
    a.legend(fontsize=7)
    p = steep["period"].values
    order = np.argsort(p)
    b.plot(p, steep["height"], ".", ms=2, color="0.6", label="waves")
    b.plot(
        p[order],
        steep["height_by_period_mean"].values[order],
        color="C0",
        label="moving average",
    )
    tt = np.linspace(p.min(), p.max(), 100)
    b.plot(
        tt,
        np.polyval(steep["height_fit"].values, tt),
        color="C3",
        label="2nd-order fit",
    )
    b.set_xlabel("wave period T [s]")
    b.set_ylabel("wave height H [m]")
    b.legend(fontsize=7)
    fig.tight_layout()
    return fig


def fig18_fssc_vs_cssc(resp):
    """Fig. 18: FSSC/CSSC bin ratios; blue favours FSSC (< 1), red favours CSSC (> 1)."""
    dofs = list(resp["dof"].values)
    names = list(resp["sea_state"].values)
    fig, axes = plt.subplots(1, len(dofs), figsize=(4 * len(dofs), 3.4), squeeze=False)
    period = resp["bin_period"].values
    for ax, dof in zip(axes[0], dofs, strict=True):
        r = resp["bin_ratio"].sel(comparison="fssc/cssc", dof=dof).values
        for i, _ss in enumerate(names):
            ok = np.isfinite(r[i])
            colours = np.where(r[i][ok] < 1, "tab:blue", "tab:red")
            ax.scatter(
                period[ok],
                np.full(ok.sum(), i),
                c=colours,
                s=20 + 400 * np.minimum(np.abs(r[i][ok] - 1), 0.5),
                marker="s",
            )
        ax.set_yticks(range(len(names)), names)
        ax.set_xlabel("period [s]")
        ax.set_title(f"{dof_label(dof)[0]}: FSSC/CSSC (blue < 1 < red)")
        ax.set_xlim(2, 25)
    fig.tight_layout()
    return fig
