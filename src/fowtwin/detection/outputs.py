"""Detection outputs: the detector dataset of a test, the GA's best parameters and Table 3.
Part of :mod:`fowtwin.detection`.
"""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd

from fowtwin.detection.detectors import (
    SCHEMES,
    _check_scheme,
    _forecast,
    _targets,
    detect,
    evaluation_instants,
    objective,
)
from fowtwin.waves import zero_upcrossing_waves

logger = logging.getLogger(__name__)

# --- outputs --------------------------------------------------------------------------------


def detection_dataset(
    train,
    parameters,
    *,
    scheme,
    update_interval_s,
    forecast="designed",
    min_waves=3,
    test=None,
):
    """The detector's estimates over a test with given parameters (``detection/{scheme}_{test}.nc``).

    Parameters
    ----------
    train : xarray.Dataset
        Test train (``Wave1Elev``, ``Hs_target``, ``Tp_target``).
    parameters : Mapping
        P1..P4 values; the scheme's parameters must be present, others are ignored.
    scheme : {"pssc", "cssc", "fssc"}
    update_interval_s : float
        Δu. [s]
    forecast : str or callable
        Name in :data:`FORECASTS`, or a forecast callable with a ``name`` (e.g.
        :class:`fowtwin.forecast.DswpForecast`).
    min_waves : int
    test : str, optional
        Test name (attribute).

    Returns
    -------
    xarray.Dataset
        ``Hs_detected``, ``Te_detected``, ``Hs_target``, ``Tp_target``, ``n_waves_window``,
        ``estimate_held`` on ``time`` (instants); scalars ``P1``..``P4`` (NaN = not a
        parameter of the scheme) and ``detection_objective``.
    """
    _check_scheme(scheme)
    p = {k: float(parameters[k]) for k in SCHEMES[scheme]}
    waves = zero_upcrossing_waves(train["Wave1Elev"].values, train["time"].values)
    instants = evaluation_instants(train["time"].values, update_interval_s)
    ds = detect(
        waves,
        instants,
        scheme=scheme,
        forecast=_forecast(forecast),
        min_waves=min_waves,
        **p,
    )
    hs_t, tp_t = _targets(train, instants)
    ds["Hs_target"] = ("time", hs_t)
    ds["Tp_target"] = ("time", tp_t)
    for k in SCHEMES["fssc"]:
        ds[k] = ((), p.get(k, np.nan))
    ds["detection_objective"] = (
        (),
        objective(ds["Hs_detected"], ds["Te_detected"], hs_t, tp_t),
    )
    ds.attrs.update(
        scheme=scheme,
        forecast=getattr(forecast, "name", forecast),
        update_interval_s=float(update_interval_s),
    )
    if test is not None:
        ds.attrs["test"] = str(test)
    logger.info(
        "%s %s: objective %.4g with %s",
        scheme.upper(),
        test or "",
        float(ds["detection_objective"]),
        p,
    )
    return ds


def best_parameters(best, scheme, fixed=None):
    """P1..P4 of a GA result (``ga/{problem}/best.nc``) for a scheme.

    Parameters
    ----------
    best : xarray.Dataset
        With ``ga_best_genes`` on ``gene``.
    scheme : {"pssc", "cssc", "fssc"}
        The scheme to evaluate; its parameters must be genes of the result (PSSC takes the
        P1 of a CSSC result).
    fixed : Mapping, optional
        Parameters held fixed in the GA (not genes of the result).

    Returns
    -------
    dict
    """
    genes = dict(
        zip(
            best["gene"].values.tolist(),
            best["ga_best_genes"].values.tolist(),
            strict=True,
        )
    )
    genes.update(dict(fixed or {}))
    missing = [k for k in SCHEMES[_check_scheme(scheme)] if k not in genes]
    if missing:
        raise ValueError(
            f"GA result has genes {list(genes)}; {scheme} needs {missing} too"
        )
    return {k: genes[k] for k in SCHEMES[scheme]}


def scheme_label(name):
    """Row label of a detection scheme: ``cssc`` -> ``CSSC``, ``fssc_dswp`` -> ``FSSC-dswp``. (str)"""
    head, _, tail = str(name).partition("_")
    return head.upper() + (f"-{tail}" if tail else "")


def table3(datasets):
    """Table 3 of the study from detection datasets.

    Parameters
    ----------
    datasets : iterable of xarray.Dataset
        :func:`detection_dataset` outputs (attributes ``scheme`` and ``test``).

    Returns
    -------
    pandas.DataFrame
        Columns ``scheme, test, P1, P2, P3, P4, Obj`` (NaN = not a parameter of the scheme);
        ``scheme`` is :func:`scheme_label` of the dataset's scheme (``FSSC-dswp``).
    """
    rows = []
    for ds in datasets:
        rows.append(
            {
                "scheme": scheme_label(ds.attrs["scheme"]),
                "test": ds.attrs.get("test", ""),
                **{k: float(ds[k]) for k in SCHEMES["fssc"]},
                "Obj": float(ds["detection_objective"]),
            }
        )
    return pd.DataFrame(rows, columns=["scheme", "test", "P1", "P2", "P3", "P4", "Obj"])
