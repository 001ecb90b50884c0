"""Workflow entries of the detection stage: one detector run and Table 3 (file in, file out)."""

from __future__ import annotations

import logging

from fowtwin.detection import best_parameters, detection_dataset, table3
from fowtwin.io import read_dataset, write_dataset, write_table

logger = logging.getLogger(__name__)

__all__ = ["run_detection", "write_table3"]


def write_table3(paths, csv_path, md_path):
    """Read detection datasets and write Table 3 (CSV and Markdown).

    Rows are ordered scheme (CSSC, FSSC, PSSC, as in the study with PSSC added), then test.

    Parameters
    ----------
    paths : iterable of path-like
    csv_path, md_path : path-like

    Returns
    -------
    pandas.DataFrame
    """
    df = table3([read_dataset(p) for p in paths])
    order = {"CSSC": 0, "FSSC": 1, "PSSC": 2}
    df = df.sort_values(
        ["scheme", "test"], key=lambda c: c.map(order) if c.name == "scheme" else c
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
):
    """Workflow entry: evaluate a scheme with a GA result's best parameters and write it.

    Parameters
    ----------
    train_path, best_path, output : path-like
        Test train, ``ga/{problem}/best.nc``, and the ``detection/{scheme}_{test}.nc`` to
        write.
    scheme, test, update_interval_s, forecast, min_waves
        See :func:`detection_dataset`.
    provenance : Mapping, optional

    Returns
    -------
    xarray.Dataset
    """

    train = read_dataset(train_path, required=["Wave1Elev", "Hs_target", "Tp_target"])
    best = read_dataset(best_path, required=["ga_best_genes"])
    ds = detection_dataset(
        train,
        best_parameters(best, scheme),
        scheme=scheme,
        update_interval_s=update_interval_s,
        forecast=forecast,
        min_waves=min_waves,
        test=test,
    )
    ds.attrs["ga_result"] = str(best_path)
    write_dataset(ds, output, provenance=provenance)
    return ds
