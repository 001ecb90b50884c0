"""Config-driven parameter sweeps (DESIGN section 6).

A sweep is a named entry of the ``sweeps:`` config section: a table of values for one or more
config keys (``parameters``), combined as a full grid or row by row (``combine``), and the one
output file of each point that is merged into the aggregate dataset (``aggregate``). The
workflow (``workflow/rules/sweeps.smk``) turns each point into a Snakemake ``module`` of the
whole workflow with that point's config and the path prefix ``results/sweeps/{name}/{point}/``,
so a point runs exactly the stages its aggregated file needs, and a point whose values did not
change keeps its files.

This module holds the parts that need no Snakemake: the table of points, the config of one
point, the config checks, and the merge of the points' datasets into one dataset with the swept
parameters as coordinates.
"""

from __future__ import annotations

import copy
import itertools
import logging
import re
from collections.abc import Mapping

import numpy as np
import pandas as pd
import xarray as xr

from fowtwin.errors import ConfigError, DatasetError
from fowtwin.io import read_dataset

logger = logging.getLogger(__name__)

__all__ = [
    "STATISTICS",
    "aggregate_points",
    "key_problems",
    "get_config_value",
    "module_name",
    "point_config",
    "set_config_value",
    "sweep_points",
]


def _rms(da, dims):
    return np.sqrt((da**2).mean(dims))


#: Summary statistics over the non-swept dimensions of an aggregated variable, by name. Each
#: keeps the variable's units.
STATISTICS = {
    "std": lambda da, dims: da.std(dims),
    "mean": lambda da, dims: da.mean(dims),
    "max": lambda da, dims: da.max(dims),
    "min": lambda da, dims: da.min(dims),
    "rms": _rms,
}

_MISSING = object()


def get_config_value(config, key):
    """Value of a dotted config key such as ``"tests.gradual.ramp_s"``.

    Parameters
    ----------
    config : Mapping
        A (validated) workflow config.
    key : str
        Dot-separated path of nested mapping keys.

    Returns
    -------
    object
        The value.

    Raises
    ------
    ConfigError
        If a part of the path does not exist; the message names the deepest existing key
        and its sub-keys.
    """
    node = config
    done = []
    for part in key.split("."):
        if not isinstance(node, Mapping) or part not in node:
            where = ".".join(done) or "<top level>"
            have = sorted(node) if isinstance(node, Mapping) else "none (not a mapping)"
            raise ConfigError(
                f"config key {key!r} does not exist: {where!r} has no key {part!r} "
                f"(its keys: {have})"
            )
        node = node[part]
        done.append(part)
    return node


def set_config_value(config, key, value):
    """Set an existing dotted config key in place.

    Parameters
    ----------
    config : dict
        Config to modify.
    key : str
        Dot-separated path of an existing key (see :func:`get_config_value`).
    value : object
        New value.

    Raises
    ------
    ConfigError
        If the key does not exist, or names a whole section (a mapping).
    """
    old = get_config_value(config, key)
    if isinstance(old, Mapping):
        raise ConfigError(
            f"config key {key!r} is a whole section ({sorted(old)}); a sweep sets one value"
        )
    *parents, last = key.split(".")
    node = config
    for part in parents:
        node = node[part]
    node[last] = value


def sweep_points(spec):
    """Table of the points of one sweep.

    Parameters
    ----------
    spec : Mapping
        One entry of the ``sweeps:`` config section: ``parameters`` (name ->
        ``{key, values, units}``) and ``combine`` (``"grid"``: every combination, first
        parameter slowest; ``"zip"``: the i-th values of every parameter together).

    Returns
    -------
    pandas.DataFrame
        One row per point, one column per parameter (in the order given), object dtype so
        that values keep their YAML type (``30`` stays ``30``, not ``30.0``). This is the
        table ``snakemake.utils.Paramspace`` wraps.

    Raises
    ------
    ConfigError
        If ``combine`` is ``zip`` and the value lists differ in length.
    """
    names = list(spec["parameters"])
    values = [list(spec["parameters"][n]["values"]) for n in names]
    combine = spec.get("combine", "grid")
    if combine == "grid":
        rows = list(itertools.product(*values))
    elif combine == "zip":
        lengths = {n: len(v) for n, v in zip(names, values, strict=True)}
        if len(set(lengths.values())) != 1:
            raise ConfigError(
                f"sweep with combine: zip needs value lists of one length; got {lengths}"
            )
        rows = list(zip(*values, strict=True))
    else:
        raise ConfigError(f"unknown sweep combine {combine!r}; allowed: grid, zip")
    return pd.DataFrame(
        [list(r) for r in rows], columns=pd.Index(names), dtype=object
    ).astype(object)


def module_name(sweep, point):
    """Snakemake module (and rule-name prefix) of one sweep point.

    Parameters
    ----------
    sweep : str
        Sweep name.
    point : str
        Point folder, as made by ``Paramspace(..., filename_params="*")``, e.g.
        ``"ramp_s~30_seed~11"``.

    Returns
    -------
    str
        A Python identifier such as ``"sweep_demo__ramp_s_30_seed_11__"``; the module's
        rules are named with it as prefix (``sweep_demo__ramp_s_30_seed_11__test_train``).
    """
    return f"sweep_{sweep}__{re.sub(r'[^A-Za-z0-9]', '_', point)}__"


def point_config(config, spec, values):
    """Config of one sweep point: the base config with the point's values set.

    Parameters
    ----------
    config : Mapping
        The validated base config.
    spec : Mapping
        The sweep (see :func:`sweep_points`).
    values : Mapping
        Parameter name -> value of this point.

    Returns
    -------
    dict
        A deep copy of ``config`` with each parameter's ``key`` set to its value and an
        empty ``sweeps`` section (a point does not sweep again).
    """
    cfg = copy.deepcopy(dict(config))
    for name, value in values.items():
        set_config_value(cfg, spec["parameters"][name]["key"], _plain(value))
    cfg["sweeps"] = {}
    return cfg


def _plain(value):
    return value.item() if isinstance(value, np.generic) else value


def key_problems(config, name, spec):
    """Problems of one sweep's parameter keys (for the config check in :mod:`fowtwin.config`).

    Each parameter's ``key`` must be an existing, non-section config key outside
    ``sweeps``/``study``.

    Parameters
    ----------
    config : Mapping
        The config after the schema check (defaults filled in).
    name : str
        Sweep name.
    spec : Mapping
        The sweep's entry of ``sweeps:``.

    Returns
    -------
    list of str
        One message per problem, naming the key, the value and what is allowed.
    """
    out = []
    for pname, par in spec["parameters"].items():
        k = f"sweeps.{name}.parameters.{pname}.key"
        root = par["key"].split(".")[0]
        if root in ("sweeps", "study"):
            out.append(
                f"config key '{k}': bad value {par['key']!r}: a sweep cannot set "
                f"'{root}'; allowed: any other config key"
            )
            continue
        try:
            old = get_config_value(config, par["key"])
        except ConfigError as err:
            out.append(f"config key '{k}': bad value {par['key']!r}: {err}")
            continue
        if isinstance(old, Mapping):
            out.append(
                f"config key '{k}': bad value {par['key']!r}: names a whole section; "
                f"allowed: one of its keys {sorted(old)}"
            )
    return out


def _check_mergeable(paths, datasets, names, variables):
    """Raise DatasetError unless the points' files can be merged (see aggregate_points)."""
    first = datasets[0]
    for name in names:
        for var in variables:
            if name in first[var].dims or name == "point":
                raise DatasetError(
                    f"sweep parameter name {name!r} clashes with a dimension of "
                    f"{var!r} in {paths[0]}; rename the parameter"
                )
    for path, ds in zip(paths[1:], datasets[1:], strict=True):
        for var in variables:
            for dim in first[var].dims:
                a, b = first[var][dim].values, ds[var][dim].values
                if a.shape != b.shape or not np.array_equal(a, b):
                    raise DatasetError(
                        f"{path}: coordinate {dim!r} of {var!r} differs from the first "
                        f"point's ({paths[0]}); points can only be merged on equal "
                        "coordinates"
                    )


def _swept_layout(values, parameters, combine):
    """Shape, per-point index, dims and parameter coordinates of the swept dimensions."""
    names = list(parameters)

    def par_coord(name, labels, dim):
        par = parameters[name]
        return xr.Variable(
            dim,
            np.asarray(labels),
            {"units": par["units"], "long_name": f"swept config key {par['key']}"},
        )

    if combine == "zip":
        coords = {n: par_coord(n, [v[n] for v in values], "point") for n in names}
        return [len(values)], [(i,) for i in range(len(values))], ("point",), coords
    labels = {n: list(dict.fromkeys(v[n] for v in values)) for n in names}
    shape = [len(labels[n]) for n in names]
    if int(np.prod(shape)) != len(values):
        raise ValueError("grid sweep: the rows are not the full product of the values")
    index = [tuple(labels[n].index(v[n]) for n in names) for v in values]
    coords = {n: par_coord(n, labels[n], n) for n in names}
    return shape, index, tuple(names), coords


def aggregate_points(
    paths,
    values,
    parameters,
    *,
    variables,
    points=None,
    combine="grid",
    statistic="std",
):
    """Merge one output of every sweep point into one dataset over the swept parameters.

    Parameters
    ----------
    paths : sequence of str or path-like
        The point's file (the sweep's ``aggregate.file``), one per point.
    values : sequence of Mapping
        Parameter name -> value of each point, in the order of ``paths``.
    parameters : Mapping
        The sweep's ``parameters`` (name -> ``{key, values, units}``), in order.
    variables : sequence of str
        Variables read from each file.
    points : sequence of str, optional
        Folder label of each point (as the workflow names them); default
        ``name~value`` joined by ``_``, as ``Paramspace(..., filename_params="*")`` does.
    combine : {"grid", "zip"}
        ``grid``: one dimension per parameter, labelled with its values in config order;
        ``zip``: one dimension ``point`` with the parameters as coordinates along it.
    statistic : str
        Key of :data:`STATISTICS`; a variable ``<var>_<statistic>`` over the swept
        dimensions summarises each point (over all its other dimensions).

    Returns
    -------
    xarray.Dataset
        The variables with the swept dimensions first, their summaries, a string variable
        ``point`` naming each point's folder label, and coordinates for each parameter with
        ``units`` and ``long_name`` (the config key).

    Raises
    ------
    DatasetError
        If a point's file lacks a variable, or its coordinates differ from the first point's
        (the message names the point and the coordinate), or a parameter name clashes with a
        dimension of the data.
    ValueError
        If ``statistic`` or ``combine`` is unknown, or the lengths disagree.
    """
    if statistic not in STATISTICS:
        raise ValueError(
            f"unknown statistic {statistic!r}; allowed: {sorted(STATISTICS)}"
        )
    if combine not in ("grid", "zip"):
        raise ValueError(f"unknown combine {combine!r}; allowed: grid, zip")
    paths, values = list(paths), [dict(v) for v in values]
    if len(paths) != len(values) or not paths:
        raise ValueError(
            f"need one parameter row per file; got {len(paths)} files, {len(values)} rows"
        )
    names = list(parameters)
    datasets = [read_dataset(p, required=variables) for p in paths]
    _check_mergeable(paths, datasets, names, variables)
    shape, index, swept_dims, coords = _swept_layout(values, parameters, combine)
    out = xr.Dataset(coords=coords)
    for var in variables:
        ref = datasets[0][var]
        data = np.empty(shape + list(ref.shape), dtype=ref.dtype)
        for idx, ds in zip(index, datasets, strict=True):
            data[idx] = ds[var].values
        da = xr.DataArray(
            data,
            dims=(*swept_dims, *ref.dims),
            coords={d: ref[d] for d in ref.dims if d in ref.coords},
            attrs=dict(ref.attrs),
        )
        out[var] = da
        summary = STATISTICS[statistic](da, list(ref.dims))
        summary.attrs = {
            "units": ref.attrs.get("units", "1"),
            "long_name": (
                f"{statistic} of {ref.attrs.get('long_name', var)} over "
                f"{', '.join(ref.dims) or 'nothing'}"
            ),
        }
        out[f"{var}_{statistic}"] = summary
    if points is None:
        points = ["_".join(f"{n}~{v[n]}" for n in names) for v in values]
    point = np.empty(shape, dtype=object)
    for idx, label in zip(index, points, strict=True):
        point[idx] = label
    out["point"] = xr.DataArray(
        point.astype(str),
        dims=swept_dims,
        attrs={"units": "1", "long_name": "sweep point label (folder under the sweep)"},
    )
    return out
