"""Figure of the schedule stage: fig 9 of the reference study (see :mod:`fowtwin.plots`), K
and C of TMD 1 over time for each controller.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

__all__ = [
    "fig09_kc_schedule",
]


def fig09_kc_schedule(schedules, test=None):
    """Fig. 9: K and C of TMD 1 over time for each controller of one test.

    Parameters
    ----------
    schedules : dict
        Controller -> schedule dataset (``stiffness``, ``damping`` on (time, tmd)).
    test : xarray.Dataset, optional
        The test train, to draw the time axis to its end.
    """
    fig, (a, b) = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    t_end = float(test["time"].values[-1]) if test is not None else None
    for name, s in schedules.items():
        t = s["time"].values
        tt = np.append(t, t_end if t_end is not None else t[-1])
        k = s["stiffness"].sel(tmd=1).values
        c = s["damping"].sel(tmd=1).values
        a.step(tt / 3600, np.append(k, k[-1]) / 1e3, where="post", label=name)
        b.step(tt / 3600, np.append(c, c[-1]) / 1e3, where="post", label=name)
    a.set_ylabel("K of TMD 1 [kN/m]")
    b.set_ylabel("C of TMD 1 [kN s/m]")
    b.set_xlabel("time [h]")
    a.legend(fontsize=8)
    fig.tight_layout()
    return fig
