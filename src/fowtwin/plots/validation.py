"""Figures of the validation stage: PSDs of the surrogate and OpenFAST per sea state, and the
study's fig 7 (simplified against full OpenFAST) with its CPU-time ratio."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from fowtwin.plots._common import dof_label
from fowtwin.validation.compare import psd

__all__ = ["fig07_simplified_vs_full", "validation_psd"]

_CHANNELS = ("PtfmSurge", "PtfmHeave", "PtfmPitch", "TwrBsMyt", "SStC1_ZQ")


def _record(ds, ch, lead_in_s):
    t = ds["time"].values
    dt = float(t[1] - t[0])
    return np.asarray(ds[ch].values, float)[t >= lead_in_s], dt


def validation_psd(pairs, sea_states, *, lead_in_s, lf_cutoff_hz, fmax=0.3):
    """PSDs of both engines per sea state (rows) and channel (columns), light and heavy.

    Parameters
    ----------
    pairs : Mapping
        Case name (``{SS}_{level}``) -> (OpenFAST reference, surrogate run).
    sea_states : sequence of str
    lead_in_s, lf_cutoff_hz : float
        Start of the analysed record [s]; LF band edge (a dotted line) [Hz].
    fmax : float
        Upper frequency of the plots [Hz].
    """
    fig, axes = plt.subplots(
        len(sea_states),
        len(_CHANNELS),
        figsize=(3.2 * len(_CHANNELS), 2.4 * len(sea_states)),
        constrained_layout=True,
        squeeze=False,
    )
    for r, ss in enumerate(sea_states):
        for c, ch in enumerate(_CHANNELS):
            ax = axes[r, c]
            for level, ls in (("light", "-"), ("heavy", "--")):
                if f"{ss}_{level}" not in pairs:
                    continue
                ref, sur = pairs[f"{ss}_{level}"]
                for ds, color, label in (
                    (ref, "k", "OpenFAST"),
                    (sur, "C1", "surrogate"),
                ):
                    x, dt = _record(ds, ch, lead_in_s)
                    f, p = psd(x, dt)
                    sel = (f > 0) & (f <= fmax)
                    ax.semilogy(
                        f[sel],
                        p[sel],
                        ls,
                        color=color,
                        lw=0.9,
                        label=f"{label}, {level}",
                    )
            ax.axvline(lf_cutoff_hz, color="0.5", lw=0.6, ls=":")
            name, unit = dof_label(ch) if ch != "SStC1_ZQ" else ("TMD 1 stroke", "m")
            if r == 0:
                ax.set_title(name)
            if c == 0:
                ax.set_ylabel(f"{ss}\nPSD [{unit}$^2$/Hz]")
            if r == len(sea_states) - 1:
                ax.set_xlabel("frequency [Hz]")
            ax.grid(alpha=0.3, which="both")
    axes[0, 0].legend(fontsize=6)
    fig.suptitle(
        "Surrogate (orange) vs OpenFAST (black): light (solid) and heavy (dashed) TMD damping"
    )
    return fig


def fig07_simplified_vs_full(full, simplified, *, lead_in_s, fmax=0.3):
    """Fig. 7: PSDs of the simplified and the full OpenFAST model in one sea, with the
    CPU-time ratio of the two runs (attrs ``openfast_cpu_s``)."""
    chans = ("PtfmSurge", "PtfmHeave", "PtfmPitch", "TwrBsMyt")
    fig, axes = plt.subplots(1, len(chans), figsize=(13, 3.2), constrained_layout=True)
    for ax, ch in zip(axes, chans, strict=True):
        for ds, color, label in ((full, "k", "full"), (simplified, "C0", "simplified")):
            x, dt = _record(ds, ch, lead_in_s)
            f, p = psd(x, dt)
            sel = (f > 0) & (f <= fmax)
            ax.semilogy(f[sel], p[sel], color=color, lw=0.9, label=label)
        name, unit = dof_label(ch)
        ax.set_title(name)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(f"PSD [{unit}$^2$/Hz]")
        ax.grid(alpha=0.3, which="both")
    axes[0].legend()
    cpu_f = float(full.attrs.get("openfast_cpu_s", np.nan))
    cpu_s = float(simplified.attrs.get("openfast_cpu_s", np.nan))
    fig.suptitle(
        f"Fig. 7: simplified vs full OpenFAST ({full.attrs.get('case_name', '')}); CPU time "
        f"{cpu_s / 60:.1f} vs {cpu_f / 60:.1f} min (ratio {cpu_f / cpu_s:.1f})"
    )
    return fig
