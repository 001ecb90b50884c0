"""Workflow entries of the detection stage: one detector run and Table 3 (file in, file out)."""

from __future__ import annotations

import logging

from fowtwin.detection import best_parameters, detection_dataset, scheme_label, table3
from fowtwin.io import read_dataset, write_dataset, write_table

logger = logging.getLogger(__name__)

__all__ = ["run_detection", "write_table3"]


def write_table3(paths, csv_path, md_path, order=("cssc", "fssc", "pssc")):
    """Read detection datasets and write Table 3 (CSV and Markdown).

    Rows are ordered by scheme (``order``, default CSSC, FSSC, PSSC, as in the study with
    PSSC added; other schemes after them), then test.

    Parameters
    ----------
    paths : iterable of path-like
    csv_path, md_path : path-like
    order : sequence of str, optional
        Scheme names in row order (e.g. the config's detection schemes).

    Returns
    -------
    pandas.DataFrame
    """
    df = table3([read_dataset(p) for p in paths])
    rank = {scheme_label(s): i for i, s in enumerate(order)}
    df = df.sort_values(
        ["scheme", "test"],
        key=lambda c: (
            c.map(lambda s: rank.get(s, len(rank))) if c.name == "scheme" else c
        ),
    )
    df = df.reset_index(drop=True)
    write_table(df, csv_path, md_path=md_path)
    logger.info("Table 3:\n%s", df.to_string(index=False))
    return df


def run_detection(
    train_path,
    best_path,
    output,
    *,
    scheme,
    test,
    update_interval_s,
    forecast="designed",
    min_waves=3,
    provenance=None,
    name=None,
    fixed_genes=None,
):
    """Workflow entry: evaluate a scheme with a GA result's best parameters and write it.

    Parameters
    ----------
    train_path, best_path, output : path-like
        Test train, ``ga/{problem}/best.nc``, and the ``detection/{scheme}_{test}.nc`` to
        write.
    scheme, test, update_interval_s, forecast, min_waves
        See :func:`detection_dataset` (``scheme`` is the detector: pssc, cssc or fssc).
    provenance : Mapping, optional
    name : str, optional
        The detection scheme's name (attribute ``scheme``; default ``scheme``), with the
        detector in attribute ``detector``.
    fixed_genes : Mapping, optional
        Parameters held fixed in the GA (``detection.future_window_s``).

    Returns
    -------
    xarray.Dataset
    """

    train = read_dataset(train_path, required=["Wave1Elev", "Hs_target", "Tp_target"])
    best = read_dataset(best_path, required=["ga_best_genes"])
    ds = detection_dataset(
        train,
        best_parameters(best, scheme, fixed=fixed_genes),
        scheme=scheme,
        update_interval_s=update_interval_s,
        forecast=forecast,
        min_waves=min_waves,
        test=test,
    )
    ds.attrs["ga_result"] = str(best_path)
    ds.attrs.update(scheme=name or scheme, detector=scheme)
    if getattr(forecast, "valid_horizon", None) is not None:  # a real forecast (dswp)
        ds["forecast_valid_horizon"] = ("time", forecast.valid_horizon)
    write_dataset(ds, output, provenance=provenance)
    return ds
