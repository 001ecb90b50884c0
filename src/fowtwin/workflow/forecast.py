"""Workflow entries of the forecast stage: the probe record and the forecast record of a test.

* :func:`write_probe`: ``results/waves/probes/{test}.nc``, the virtual upstream probe
  (:func:`fowtwin.forecast.probe_test_train`) or a measured record named in
  ``forecast.probe.records`` (checked by :func:`read_probe_record`);
* :func:`write_forecast`: ``results/forecast/{test}.nc``, the linear DSWP issued at every
  detector update instant, cut to the predictable zone, with its error against the true
  hull elevation (:func:`fowtwin.forecast.fssc.forecast_record`).

The water depth h is the model's (``water_depth`` of ``results/model/surrogate.nc``, the
deck's WtrDpth), not a config number.
"""

from __future__ import annotations

import logging

import numpy as np

from fowtwin.detection import evaluation_instants
from fowtwin.errors import DatasetError
from fowtwin.forecast import probe_test_train
from fowtwin.forecast.fssc import block_bands, forecast_record, record_predictor
from fowtwin.io import read_dataset, write_dataset

logger = logging.getLogger(__name__)

__all__ = [
    "forecast_dataset",
    "model_depth",
    "read_probe_record",
    "write_forecast",
    "write_probe",
]


def model_depth(path):
    """Water depth h of the model file (``water_depth``). [m]

    Raises
    ------
    fowtwin.errors.DatasetError
        If the file lacks ``water_depth`` or it is not a positive number.
    """
    depth = float(read_dataset(path, required=["water_depth"])["water_depth"])
    if not (np.isfinite(depth) and depth > 0):
        raise DatasetError(f"{path}: water_depth = {depth!r} m must be > 0")
    return depth


def read_probe_record(path, *, dt, start, end):
    """A measured probe record, checked against the test it stands for.

    Parameters
    ----------
    path : path-like
        netCDF file with ``probe_elevation`` [m] on ``time`` [s] (the test's clock).
    dt : float
        Required sample step (``forecast.probe.dt``). [s]
    start, end : float
        Time span of the test train the record must cover. [s]

    Returns
    -------
    xarray.Dataset
        ``probe_elevation`` on ``time``.

    Raises
    ------
    fowtwin.errors.DatasetError
        If the file is unreadable, lacks ``probe_elevation`` on ``time``, has non-finite
        values, a non-uniform step or one other than ``dt``, or does not cover the test.
    """
    ds = read_dataset(path, required=["probe_elevation"], dims=["time"])
    da = ds["probe_elevation"]
    if da.dims != ("time",):
        raise DatasetError(
            f"{path}: probe_elevation must be on (time,) only, got {da.dims}"
        )
    t = ds["time"].values.astype(float)
    step = np.diff(t)
    if t.size < 2 or not np.allclose(step, dt, rtol=0, atol=1e-6 * dt):
        got = f"{step.min():g}..{step.max():g}" if step.size else "one sample"
        raise DatasetError(
            f"{path}: probe time step must be uniform forecast.probe.dt = {dt} s, got {got} s"
        )
    if not np.isfinite(da.values).all():
        raise DatasetError(f"{path}: probe_elevation has non-finite values")
    if t[0] > start + 1e-6 or t[-1] < end - 1e-6:
        raise DatasetError(
            f"{path}: probe record spans [{t[0]:g}, {t[-1]:g}] s; the test needs "
            f"[{start:g}, {end:g}] s"
        )
    return ds[["probe_elevation"]]


def write_probe(
    output,
    *,
    test,
    spec,
    sea_states,
    synthesis,
    model,
    probe,
    record=None,
    train=None,
    provenance=None,
):
    """Workflow entry: the probe record of one test (``waves/probes/{test}.nc``).

    Parameters
    ----------
    output : path-like
    test : str
        Test name.
    spec : Mapping
        ``tests.{test}`` (``sequence``, ``block_s``, ``ramp_s``, ``seed``).
    sea_states, synthesis : Mapping
        Sea-state specs and wave-synthesis settings.
    model : path-like
        Model file with ``water_depth``.
    probe : Mapping
        ``distance_m`` [m], ``dt`` [s], ``noise_fraction`` [-], ``seed``.
    record, train : path-like, optional
        A measured probe record and the test train it must cover (both or neither).
    provenance : Mapping, optional

    Returns
    -------
    xarray.Dataset
    """
    depth = model_depth(model)
    if record is not None:
        t = read_dataset(train, required=["Wave1Elev"])["time"].values
        ds = read_probe_record(record, dt=probe["dt"], start=t[0], end=t[-1])
        ds.attrs.update(
            probe_distance_m=float(probe["distance_m"]),
            water_depth_m=depth,
            noise_fraction=0.0,
            wave_heading_deg=0.0,
            probe_source=str(record),
        )
    else:
        synth = {k: v for k, v in synthesis.items() if k != "dt"}
        ds = probe_test_train(
            sea_states,
            spec["sequence"],
            spec["block_s"],
            ramp_s=spec["ramp_s"],
            seed=spec["seed"],
            dt=probe["dt"],
            distance_m=probe["distance_m"],
            depth_m=depth,
            noise_fraction=probe["noise_fraction"],
            rng=np.random.default_rng([probe["seed"], spec["seed"]]),
            **synth,
        )
        ds.attrs["probe_source"] = "virtual"
    ds.attrs["test"] = test
    write_dataset(ds, output, provenance=provenance)
    return ds


def forecast_dataset(
    train, probe, *, spec, sea_states, synthesis, settings, update_interval_s
):
    """The forecast record of one test from its train and probe record (datasets).

    Parameters
    ----------
    train, probe : xarray.Dataset
        The test train (``Wave1Elev``, ``block_start``, ``block_end``) and its probe record
        (``probe_elevation``, attrs ``probe_distance_m``, ``water_depth_m``).
    spec, sea_states, synthesis, settings, update_interval_s
        As for :func:`write_forecast`.

    Returns
    -------
    xarray.Dataset
    """
    dt = float(settings["probe"]["dt"])
    horizon = dt * np.arange(1, int(np.floor(settings["horizon_s"] / dt + 1e-9)) + 1)
    bands = block_bands(
        sea_states,
        spec["sequence"],
        seed=spec["seed"],
        energy_fraction=settings["predictor"]["energy_fraction"],
        **synthesis,
    )
    predictor = record_predictor(
        bands,
        sea_states,
        distance_m=float(probe.attrs["probe_distance_m"]),
        depth_m=float(probe.attrs["water_depth_m"]),
        dt=dt,
        predictor=settings["predictor"],
        horizon=horizon,
    )
    instants = evaluation_instants(train["time"].values, update_interval_s)
    ds = forecast_record(predictor, probe, train, instants, horizon, bands)
    ds.attrs["test"] = str(probe.attrs.get("test", ""))
    logger.info(
        "forecast: zone [%.0f, %.0f] s, nrms at %s s: %s",
        *predictor.zone,
        horizon[[0, horizon.size // 2, -1]],
        np.round(ds["forecast_nrms_error"].values[[0, horizon.size // 2, -1]], 3),
    )
    return ds


def write_forecast(
    output,
    *,
    train,
    probe,
    spec,
    sea_states,
    synthesis,
    settings,
    update_interval_s,
    provenance=None,
):
    """Workflow entry: the forecast record of one test (``forecast/{test}.nc``).

    Parameters
    ----------
    output, train, probe : path-like
        The record to write, the test train and its probe record.
    spec, sea_states, synthesis : Mapping
        As for :func:`write_probe`.
    settings : Mapping
        :func:`fowtwin.workflow.forecast_settings`.
    update_interval_s : float
        Δu: the forecast is issued at the detector's update instants. [s]
    provenance : Mapping, optional

    Returns
    -------
    xarray.Dataset
        :func:`forecast_dataset`.
    """
    ds = forecast_dataset(
        read_dataset(train, required=["Wave1Elev", "block_start", "block_end"]),
        read_dataset(probe, required=["probe_elevation"]),
        spec=spec,
        sea_states=sea_states,
        synthesis=synthesis,
        settings=settings,
        update_interval_s=update_interval_s,
    )
    write_dataset(ds, output, provenance=provenance)
    return ds
