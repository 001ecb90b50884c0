"""What the forecast is worth: the weighted FSSC/CSSC ratio of Table 7 over the
value-of-forecast sweep (probe distance × forecast horizon P3), perfect and real forecasts.

The sweep (config ``sweeps.forecast_value``) runs test 1 at every (L, P3) point; its aggregate
holds the Table 7 cells (``weighted_ratio`` on comparison, dof, sea_state) of every point.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = ["SOURCES", "forecast_value_table"]

#: Forecast source -> the comparison whose Table 7 average measures it.
SOURCES = {"designed": "fssc/cssc", "dswp": "fssc_dswp/cssc"}


def forecast_value_table(sweep, *, distance="distance_m", horizon="P3"):
    """Table 7 average of FSSC/CSSC per probe distance, P3 and forecast source.

    Parameters
    ----------
    sweep : xarray.Dataset
        The sweep aggregate (``results/sweeps/forecast_value.nc``): ``weighted_ratio`` on
        (``distance``, ``horizon``, ``comparison``, ``dof``, ``sea_state``).
    distance, horizon : str
        Names of the swept parameters (probe distance [m], fixed P3 [s]).

    Returns
    -------
    pandas.DataFrame
        Columns ``distance_m``, ``P3``, ``forecast`` (designed | dswp), ``ratio`` (the mean
        of the Table 7 cells over DOFs and sea states, < 1: FSSC better than CSSC) and
        ``gain_kept`` (dswp rows: (1 − ratio_dswp) / (1 − ratio_designed), the share of the
        perfect forecast's gain a real forecast keeps; NaN when the perfect gain is 0).

    Raises
    ------
    KeyError
        If a comparison of :data:`SOURCES` is missing from the sweep.
    """
    r = sweep["weighted_ratio"].mean(("dof", "sea_state"))
    rows = []
    for d in sweep[distance].values:
        for p3 in sweep[horizon].values:
            cell = r.sel({distance: d, horizon: p3})
            perfect = float(cell.sel(comparison=SOURCES["designed"]))
            for src, comp in SOURCES.items():
                ratio = float(cell.sel(comparison=comp))
                gain = 1.0 - perfect
                kept = (1.0 - ratio) / gain if src == "dswp" and gain != 0 else np.nan
                rows.append(
                    {
                        "distance_m": float(d),
                        "P3": float(p3),
                        "forecast": src,
                        "ratio": ratio,
                        "gain_kept": kept,
                    }
                )
    return pd.DataFrame(rows)
