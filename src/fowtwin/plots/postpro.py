"""Figures of the post-processing stage: figs 14-18 of the reference study (see
:mod:`fowtwin.plots`): a response split by sea-state block, RAOs, bin-area ratios of every
controller against the locked TMDs (the study's "fixed" case) and the passive tuning, wave
steepness, and the ratio squares of FSSC against CSSC and of each controller against the
baselines.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from fowtwin.plots._common import dof_label
from fowtwin.postpro import split_by_block

__all__ = [
    "fig14_split_response",
    "fig15_rao",
    "fig16_ratio_vs_baselines",
    "fig17_steepness",
    "fig18_ratio_squares",
]


def fig14_split_response(
    run, test, *, dofs=("PtfmHeave", "PtfmPitch", "TwrBsMyt"), controller="locked"
):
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
    fig.suptitle(f"response of the '{controller}' case split by sea state")
    fig.tight_layout()
    return fig


def fig15_rao(resp, *, controller="locked", alongside="passive"):
    """Fig. 15: RAO per block where the wave PSD exceeds the 5 % threshold, against period;
    ``controller`` solid, ``alongside`` (if run) dashed."""
    dofs = list(resp["dof"].values)
    shown = [c for c in (controller, alongside) if c in resp["controller"].values]
    fig, axes = plt.subplots(1, len(dofs), figsize=(4 * len(dofs), 3.4), squeeze=False)
    with np.errstate(divide="ignore"):
        period = 1.0 / resp["frequency"].values
    for ax, dof in zip(axes[0], dofs, strict=True):
        for style, c in zip(("-", "--"), shown, strict=False):
            rao = resp[f"rao_{dof}"].sel(controller=c)
            for i, ss in enumerate(resp["sea_state"].values):
                ax.plot(
                    period,
                    rao.sel(sea_state=ss),
                    style,
                    color=f"C{i}",
                    lw=1,
                    label=f"{ss} {c}",
                )
        name, _ = dof_label(dof)
        ax.set_title(name)
        ax.set_xlabel("period [s]")
        ax.set_ylabel(f"RAO [{resp[f'rao_{dof}'].attrs['units']}]")
        ax.set_xlim(2, 25)
    axes[0, 0].legend(fontsize=6, ncol=2)
    fig.suptitle(
        f"RAO at or above {resp.attrs['threshold']:.0%} input threshold "
        f"({' solid, '.join(shown)}{' dashed' if len(shown) > 1 else ''})"
    )
    fig.tight_layout()
    return fig


def _ratio_axes(resp, comparisons, title):
    dofs = list(resp["dof"].values)
    fig, axes = plt.subplots(
        len(comparisons),
        len(dofs),
        figsize=(4 * len(dofs), 2.4 * len(comparisons)),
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


def fig16_ratio_vs_baselines(resp):
    """Fig. 16: bin-area ratios of every controller to the locked TMDs and to the passive
    tuning, per block's valid band."""
    comps = [
        str(c)
        for c in resp["comparison"].values
        if str(c).endswith(("/locked", "/passive"))
    ]
    return _ratio_axes(
        resp,
        comps,
        "response of each controller v. locked and v. passive (below 1: better)",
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


def fig18_ratio_squares(resp):
    """Fig. 18: bin ratios as squares, one row of blocks per comparison (the study's
    FSSC/CSSC first, then each controller v. locked and v. passive); blue favours the
    numerator (< 1), red the denominator (> 1)."""
    dofs = list(resp["dof"].values)
    names = list(resp["sea_state"].values)
    comps = [str(c) for c in resp["comparison"].values]
    comps = sorted(comps, key=lambda c: c != "fssc/cssc")
    fig, axes = plt.subplots(
        len(comps),
        len(dofs),
        figsize=(4 * len(dofs), 1.6 + 0.45 * len(names) * len(comps)),
        squeeze=False,
        sharex=True,
    )
    period = resp["bin_period"].values
    for row, comp in enumerate(comps):
        for ax, dof in zip(axes[row], dofs, strict=True):
            r = resp["bin_ratio"].sel(comparison=comp, dof=dof).values
            for i, _ss in enumerate(names):
                ok = np.isfinite(r[i])
                colours = np.where(r[i][ok] < 1, "tab:blue", "tab:red")
                ax.scatter(
                    period[ok],
                    np.full(ok.sum(), i),
                    c=colours,
                    s=10 + 200 * np.minimum(np.abs(r[i][ok] - 1), 0.5),
                    marker="s",
                )
            ax.set_yticks(range(len(names)), names)
            ax.set_title(f"{dof_label(dof)[0]}: {comp}", fontsize=8)
            ax.set_xlim(2, 25)
    for ax in axes[-1]:
        ax.set_xlabel("period [s]")
    fig.suptitle("bin ratios dA1/dA2 (blue < 1 < red)")
    fig.tight_layout()
    return fig
