"""Shared pieces of the figure modules: atomic PNG output and the DOF axis labels."""

from __future__ import annotations

import matplotlib.pyplot as plt

from fowtwin.io import atomic_path

__all__ = [
    "dof_label",
    "save_figure",
]

_LABELS = {
    "PtfmHeave": ("Heave", "m"),
    "PtfmPitch": ("Pitch", "degree"),
    "TwrBsMyt": ("TwrBsMyt", "kN m"),
    "PtfmSurge": ("Surge", "m"),
}


def save_figure(fig, path, *, dpi=120):
    """Save a figure as PNG via a temporary file and close it.

    The PNG carries no creation time, so reruns give identical bytes.
    """
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=dpi, metadata={"Software": None})
    plt.close(fig)


def dof_label(dof):
    """Display name and unit of an engine channel (``PtfmPitch`` -> ``("Pitch", "degree")``)."""
    name, unit = _LABELS.get(dof, (dof, ""))
    return name, unit
