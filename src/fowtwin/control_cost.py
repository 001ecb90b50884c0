"""What control costs: TMD stroke against its end stops, damper power and retuning effort.

* :func:`exceedance_probability`: P(|x| > L) of a zero-mean Gaussian stroke of standard
  deviation σ, the linear model's prediction the lookup GA penalises
  (:func:`fowtwin.lookup.stroke_penalty`).
* :func:`stroke_excursions`: excursions of a stroke record past ±L (each entry into
  |x| > L counts once).
* :func:`run_cost`: per TMD of one run, stroke std and max, excursions past the limit, the
  mean power dissipated by the damper C·u̇² and the commanded K and C change rates.
* :func:`control_cost_table`: one row per controller and test (``tables/control_cost.csv``).

References
----------
.. [1] S. O. Rice, "Mathematical analysis of random noise", Bell System Technical Journal
   23(3), 282-332, 1944, doi:10.1002/j.1538-7305.1944.tb00874.x (Gaussian level
   exceedance).
"""

from __future__ import annotations

import numpy as np
from scipy.special import erfc

from fowtwin.engines import TMDS, schedule_is_locked

__all__ = [
    "COST_COLUMNS",
    "control_cost_table",
    "exceedance_probability",
    "run_cost",
    "stroke_excursions",
]


def exceedance_probability(std, limit):
    """P(|x| > L) of a zero-mean Gaussian stroke, erfc(L / (√2 σ)). [-]

    Parameters
    ----------
    std : array-like
        Stroke standard deviation σ, >= 0 (0 gives 0). [m]
    limit : float
        Stroke limit L, > 0. [m]

    Returns
    -------
    numpy.ndarray
        Probability per σ. [-]

    Raises
    ------
    ValueError
        If ``limit`` is not positive and finite or a σ is negative.
    """
    s = np.asarray(std, dtype=float)
    if not (np.isfinite(limit) and limit > 0):
        raise ValueError(f"stroke limit must be positive and finite [m], got {limit!r}")
    if np.any(s < 0):
        raise ValueError(f"stroke std must be >= 0 [m], got {std!r}")
    with np.errstate(divide="ignore"):
        return np.where(
            s > 0, erfc(limit / (np.sqrt(2.0) * np.where(s > 0, s, 1.0))), 0.0
        )


def stroke_excursions(stroke, limit):
    """Number of excursions of a stroke record past ±L (entries into |x| > L). [-]

    Parameters
    ----------
    stroke : array-like, shape (..., n)
        Stroke on a time axis (last). [m]
    limit : float
        Stroke limit L. [m]

    Returns
    -------
    numpy.ndarray of int
        Excursions per record (a record that starts beyond the limit counts one).
    """
    beyond = np.abs(np.asarray(stroke, dtype=float)) > limit
    starts = beyond[..., 1:] & ~beyond[..., :-1]
    return starts.sum(-1) + beyond[..., 0]


def _on_grid(schedule, name, time):
    """Schedule variable ``name`` (time, tmd) held piecewise constant on ``time``."""
    idx = np.searchsorted(schedule["time"].values, time, side="right") - 1
    return schedule[name].transpose("time", "tmd").values[np.clip(idx, 0, None)]


def run_cost(run, schedule, *, limit, skip_s=0.0):
    """Cost of control of one run, per TMD.

    Parameters
    ----------
    run : xarray.Dataset
        Engine result: ``SStC{n}_ZQ`` [m] and ``SStC{n}_ZQD`` [m s-1] on ``time``.
    schedule : xarray.Dataset
        The run's K/C schedule (:func:`fowtwin.schedule.controller_schedule`).
    limit : float
        Stroke limit L (``tmd.stroke_limit_m``). [m]
    skip_s : float
        Start-up time left out of the statistics. [s]

    Returns
    -------
    dict of numpy.ndarray, shape (3,)
        ``stroke_std`` [m], ``stroke_max`` (max |x|) [m], ``excursions`` [-],
        ``damper_power`` (mean C u̇²) [W], ``stiffness_rate`` and ``damping_rate`` (total
        commanded change per hour, Σ|ΔK| / duration) [N m-1 h-1], [N s m-1 h-1]. A locked
        run has zero stroke, power and rates.
    """
    t = run["time"].values
    sel = t >= skip_s
    x = np.stack([run[f"SStC{n}_ZQ"].values[sel] for n in TMDS])
    v = np.stack([run[f"SStC{n}_ZQD"].values[sel] for n in TMDS])
    hours = (t[sel][-1] - t[sel][0]) / 3600.0
    if schedule_is_locked(schedule):
        zero = np.zeros(len(TMDS))
        power, k_rate, c_rate = zero, zero, zero
    else:
        c = _on_grid(schedule, "damping", t[sel]).T
        power = (c * v**2).mean(-1)
        in_run = schedule["time"].values <= t[sel][-1]
        k = schedule["stiffness"].transpose("time", "tmd").values[in_run]
        cc = schedule["damping"].transpose("time", "tmd").values[in_run]
        k_rate = np.abs(np.diff(k, axis=0)).sum(0) / hours
        c_rate = np.abs(np.diff(cc, axis=0)).sum(0) / hours
    return {
        "stroke_std": x.std(-1),
        "stroke_max": np.abs(x).max(-1),
        "excursions": stroke_excursions(x, limit),
        "damper_power": power,
        "stiffness_rate": k_rate,
        "damping_rate": c_rate,
    }


#: Columns of :func:`control_cost_table` after ``controller`` and ``test``.
COST_COLUMNS = (
    "stroke_std_m",
    "stroke_max_m",
    "excursions",
    "damper_power_kW",
    "stiffness_rate_kN_m_per_h",
    "damping_rate_kN_s_m_per_h",
)


def control_cost_table(runs, schedules, *, limit, skip_s=0.0):
    """One row per controller and test: what the control costs (``tables/control_cost.csv``).

    Parameters
    ----------
    runs, schedules : Mapping
        (controller, test) -> run dataset / its schedule.
    limit : float
        Stroke limit L. [m]
    skip_s : float
        Start-up time left out. [s]

    Returns
    -------
    pandas.DataFrame
        ``controller``, ``test`` and :data:`COST_COLUMNS`: the largest stroke std and
        |stroke| over the TMDs [m], the excursions past ±L summed over the TMDs, the mean
        damper power per TMD (mean over the TMDs) [kW], and the commanded K and C change
        rates of TMD 1 [kN m-1 h-1], [kN s m-1 h-1]; the stroke limit is the ``attrs``
        entry ``stroke_limit_m``.
    """
    import pandas as pd

    rows = []
    for (controller, test), run in runs.items():
        cost = run_cost(run, schedules[controller, test], limit=limit, skip_s=skip_s)
        rows.append(
            {
                "controller": controller,
                "test": test,
                "stroke_std_m": float(cost["stroke_std"].max()),
                "stroke_max_m": float(cost["stroke_max"].max()),
                "excursions": int(cost["excursions"].sum()),
                "damper_power_kW": float(cost["damper_power"].mean() / 1e3),
                "stiffness_rate_kN_m_per_h": float(cost["stiffness_rate"][0] / 1e3),
                "damping_rate_kN_s_m_per_h": float(cost["damping_rate"][0] / 1e3),
            }
        )
    df = pd.DataFrame(rows, columns=["controller", "test", *COST_COLUMNS])
    df.attrs["stroke_limit_m"] = float(limit)
    return df
