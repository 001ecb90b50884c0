"""netCDF I/O: the variable registry, atomic lossless writes and checked reads.

Every dataset fowtwin writes goes through :func:`write_dataset`, which

* applies ``units``/``long_name`` (and ``standard_name``) from the registry
  ``variables.yaml`` to every variable and coordinate it lists, and refuses any other variable
  that does not carry its own ``units`` and ``long_name``;
* stamps provenance attributes (``fowtwin_version``, ``config_sha256``, the config section as
  YAML, ``engine``/``engine_version`` when given) and never a wall-clock time, so the same
  config and seed give byte-identical files;
* compresses with lossless zlib only and writes to a temporary file in the target folder that
  is renamed over the final name, so a killed job never leaves a half-written file under it.

:func:`read_dataset` loads a file fully into memory and checks the variables a caller needs,
turning library errors into a :class:`~fowtwin.errors.DatasetError` that names the file.

References
----------
.. [1] B. Eaton et al., "NetCDF Climate and Forecast (CF) Metadata Conventions", version
   1.10, 2022, https://cfconventions.org (``units``, ``long_name``, ``standard_name``).
.. [2] "Digital Twin Model Development for Mitigating Floating Offshore Wind Turbine
   Motions Due to Wave Actions", the reference study whose results these files hold.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import tempfile
from collections.abc import Iterable, Mapping
from functools import cache
from importlib.resources import files
from pathlib import Path
from types import MappingProxyType

import numpy as np
import xarray as xr
import yaml

from fowtwin import __version__, yaml_text
from fowtwin.errors import DatasetError

__all__ = [
    "VARIABLES",
    "atomic_path",
    "plain",
    "config_sha256",
    "provenance",
    "read_dataset",
    "read_stack",
    "table_provenance_path",
    "variable_attrs",
    "write_dataset",
    "write_table",
]


@cache
def _registry():
    text = files("fowtwin").joinpath("variables.yaml").read_text(encoding="utf-8")
    entries = yaml_text.safe_load(text)
    return MappingProxyType({k: MappingProxyType(dict(v)) for k, v in entries.items()})


#: Read-only mapping name -> {units, long_name[, standard_name]} loaded from variables.yaml.
VARIABLES = _registry()


def variable_attrs(name):
    """Registry attributes of one variable.

    Parameters
    ----------
    name : str
        A name listed in ``variables.yaml``.

    Returns
    -------
    dict
        ``units``, ``long_name`` and, where defined, ``standard_name``.

    Raises
    ------
    KeyError
        If the name is not in the registry (the message lists close names).
    """
    try:
        return dict(VARIABLES[name])
    except KeyError:
        close = [k for k in VARIABLES if k.lower().startswith(name[:3].lower())]
        raise KeyError(
            f"{name!r} is not in fowtwin's variable registry (variables.yaml); "
            f"similar names: {close or 'none'}"
        ) from None


def config_sha256(config):
    """SHA-256 of a config (section) as canonical, key-sorted YAML text.

    Parameters
    ----------
    config : Mapping
        Any YAML-serialisable mapping.

    Returns
    -------
    str
        Hex digest.
    """
    text = yaml.safe_dump(plain(config), sort_keys=True, default_flow_style=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def provenance(section_name, section, *, engine=None, engine_version=None):
    """Provenance attributes for a dataset derived from one config section.

    Parameters
    ----------
    section_name : str
        Name of the config section (e.g. ``"waves"``).
    section : Mapping
        The values of that section that the dataset depends on.
    engine, engine_version : str, optional
        Simulation engine that produced the data, and its version string.

    Returns
    -------
    dict
        Attributes for :func:`write_dataset`.
    """
    attrs = {
        "fowtwin_version": __version__,
        "config_section": section_name,
        "config_sha256": config_sha256(section),
        "config_yaml": yaml.safe_dump(plain(section), sort_keys=True),
    }
    if engine is not None:
        attrs["engine"] = str(engine)
        attrs["engine_version"] = str(engine_version or "unknown")
    return attrs


def plain(obj):
    """Turn Snakemake/YAML containers and NumPy scalars into plain Python for YAML."""
    if isinstance(obj, Mapping):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; rename it over ``path`` only on success.

    Parameters
    ----------
    path : str or path-like
        Final file name. Its folder is created.

    Yields
    ------
    pathlib.Path
        Temporary file to write to. It is removed if the block raises.
    """
    final = Path(path)
    final.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(
        prefix=f".{final.name}.", suffix=".tmp", dir=final.parent
    )
    os.close(fd)
    tmp = Path(tmp)
    try:
        yield tmp
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, final)
    finally:
        if tmp.exists():
            tmp.unlink()


def _apply_registry(ds):
    ds = ds.copy()
    for name, target in ds.variables.items():
        if name in VARIABLES:
            reg = VARIABLES[name]
            units = target.attrs.get("units")
            if units is not None and units != reg["units"]:
                raise DatasetError(
                    f"variable {name!r} has units {units!r} but the registry says "
                    f"{reg['units']!r}; convert it before writing"
                )
            target.attrs.update(reg)
        elif not {"units", "long_name"} <= set(target.attrs):
            raise DatasetError(
                f"variable {name!r} is not in the registry (variables.yaml) and lacks its "
                "own 'units' and 'long_name' attributes"
            )
    return ds


def _encoding(ds):
    enc = {}
    for name, var in ds.variables.items():
        if var.dtype.kind in "fiub" and var.ndim > 0:
            enc[name] = {"zlib": True, "complevel": 4, "shuffle": True}
            if var.dtype.kind == "f":
                enc[name]["_FillValue"] = None
        elif var.dtype.kind in "OU":
            enc[name] = {"dtype": str}
    return enc


def write_dataset(ds, path, *, provenance=None):
    """Write a dataset to netCDF4 atomically, losslessly and with registry attributes.

    Parameters
    ----------
    ds : xarray.Dataset
        Data to write. Complex variables must be split beforehand (netCDF has no complex type).
    path : str or path-like
        Final file name (``.nc``).
    provenance : Mapping, optional
        Global attributes, typically from :func:`provenance`.

    Returns
    -------
    pathlib.Path
        The written path.

    Raises
    ------
    DatasetError
        If a variable is unknown to the registry and lacks ``units``/``long_name``, has units
        that contradict the registry, or is complex.
    """
    for name, var in ds.variables.items():
        if np.iscomplexobj(var.values):
            raise DatasetError(
                f"variable {name!r} is complex; split it into real/imaginary parts first"
            )
    out = _apply_registry(ds)
    out.attrs = {**{k: v for k, v in ds.attrs.items()}, **dict(provenance or {})}
    out.attrs.setdefault("fowtwin_version", __version__)
    out.attrs.setdefault("Conventions", "CF-1.10")
    with atomic_path(path) as tmp:
        out.to_netcdf(tmp, format="NETCDF4", engine="netcdf4", encoding=_encoding(out))
    return Path(path)


def read_dataset(path, *, required: Iterable[str] = (), dims: Iterable[str] = ()):
    """Load a fowtwin netCDF file fully into memory and check its contents.

    Parameters
    ----------
    path : str or path-like
        File to read.
    required : iterable of str
        Variables (or coordinates) that must be present.
    dims : iterable of str
        Dimensions that must be present.

    Returns
    -------
    xarray.Dataset
        The loaded dataset (the file is closed again).

    Raises
    ------
    DatasetError
        If the file is missing, is not a readable netCDF file (e.g. truncated), or lacks a
        required variable or dimension.
    """
    path = Path(path)
    if not path.is_file():
        raise DatasetError(f"{path}: no such file")
    try:
        ds = xr.load_dataset(path, engine="netcdf4")
    except Exception as err:  # netCDF4/HDF5 raise OSError, RuntimeError or ValueError
        raise DatasetError(
            f"{path}: not a readable netCDF file ({type(err).__name__}: {err}); "
            "it may be truncated or corrupt: delete it and rerun the rule that makes it"
        ) from err
    missing = [v for v in required if v not in ds.variables]
    if missing:
        raise DatasetError(
            f"{path}: missing variable(s) {missing}; present: {sorted(map(str, ds.variables))}"
        )
    missing_dims = [d for d in dims if d not in ds.dims]
    if missing_dims:
        raise DatasetError(
            f"{path}: missing dimension(s) {missing_dims}; has {dict(ds.sizes)}"
        )
    return ds


def read_stack(paths, *, variable, dims):
    """Read one variable from many files into one DataArray stacked along new dims.

    Parameters
    ----------
    paths : Mapping
        Key tuple (one label per new dim) -> file path.
    variable : str
        Variable to read from each file.
    dims : tuple of str
        Names of the new dims, in key order.

    Returns
    -------
    xarray.DataArray
        The variable with the new dims first, labels sorted as given.
    """
    keys = list(paths)
    labels = [list(dict.fromkeys(k[i] for k in keys)) for i in range(len(dims))]
    first = read_dataset(paths[keys[0]], required=[variable])[variable]
    data = np.empty([len(lab) for lab in labels] + list(first.shape), dtype=first.dtype)
    for key in keys:
        arr = read_dataset(paths[key], required=[variable])[variable]
        if arr.shape != first.shape:
            raise DatasetError(
                f"{paths[key]}: {variable} has shape {arr.shape}, expected {first.shape}"
            )
        data[tuple(lab.index(k) for lab, k in zip(labels, key, strict=True))] = (
            arr.values
        )
    coords = {d: lab for d, lab in zip(dims, labels, strict=True)}
    coords.update({d: first[d].values for d in first.dims if d in first.coords})
    return xr.DataArray(data, dims=(*dims, *first.dims), coords=coords, name=variable)


def table_provenance_path(csv_path):
    """The provenance sidecar of a table: ``x.csv`` -> ``x.provenance.yaml``. (pathlib.Path)"""
    return Path(csv_path).with_suffix(".provenance.yaml")


def write_table(df, csv_path, *, md_path=None, float_format="%.4g", provenance=None):
    """Write a pandas table as CSV (and optionally Markdown) atomically.

    The CSV holds the table's columns only. With ``provenance``, its attributes (e.g. from
    :func:`provenance`, with the ``engine`` and ``engine_version`` that produced the data)
    go to the sidecar :func:`table_provenance_path` as YAML, and the Markdown table gets a
    last line naming the engine.

    Parameters
    ----------
    df : pandas.DataFrame
        The table.
    csv_path : str or path-like
        CSV output.
    md_path : str or path-like, optional
        Markdown output (pipe table).
    float_format : str
        printf-style format of floats in both files.
    provenance : Mapping, optional
        Provenance attributes of the table.

    Returns
    -------
    None
    """
    with atomic_path(csv_path) as tmp:
        df.to_csv(tmp, index=False, float_format=float_format)
    if provenance is not None:
        with atomic_path(table_provenance_path(csv_path)) as tmp:
            tmp.write_text(
                yaml.safe_dump(plain(dict(provenance)), sort_keys=True),
                encoding="utf-8",
            )
    if md_path is not None:
        cols = [str(c) for c in df.columns]
        lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
        for row in df.itertuples(index=False):
            cells = [
                (float_format % v)
                if isinstance(v, float) and np.isfinite(v)
                else str(v)
                for v in row
            ]
            lines.append("| " + " | ".join(cells) + " |")
        if provenance is not None and "engine" in provenance:
            version = provenance.get("engine_version", "unknown")
            lines += ["", f"Engine: {provenance['engine']} ({version})."]
        with atomic_path(md_path) as tmp:
            tmp.write_text("\n".join(lines) + "\n", encoding="utf-8")
