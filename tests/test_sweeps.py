"""Sweep tables, point configs, config checks and aggregation (fowtwin.sweeps)."""

import copy

import numpy as np
import pytest
import xarray as xr
from snakemake.utils import Paramspace

from fowtwin.config import validate_config
from fowtwin.errors import ConfigError, DatasetError
from fowtwin.io import write_dataset
from fowtwin.sweeps import (
    aggregate_points,
    get_config_value,
    module_name,
    point_config,
    set_config_value,
    sweep_points,
)

PARAMS = {
    "ramp_s": {"key": "tests.gradual.ramp_s", "values": [10, 30], "units": "s"},
    "mass": {"key": "tmd.mass", "values": [5e5, 6e5, 7e5], "units": "kg"},
}


def _spec(**kw):
    spec = {
        "active": True,
        "combine": "grid",
        "parameters": copy.deepcopy(PARAMS),
        "aggregate": {"file": "waves/test_gradual.nc", "variables": ["x"]},
    }
    spec.update(kw)
    return spec


def test_grid_is_full_product_first_parameter_slowest():
    table = sweep_points(_spec())
    assert list(table.columns) == ["ramp_s", "mass"]
    assert table.values.tolist() == [
        [10, 5e5],
        [10, 6e5],
        [10, 7e5],
        [30, 5e5],
        [30, 6e5],
        [30, 7e5],
    ]


def test_zip_pairs_values_and_checks_lengths():
    spec = _spec(combine="zip")
    spec["parameters"]["mass"]["values"] = [5e5, 6e5]
    assert sweep_points(spec).values.tolist() == [[10, 5e5], [30, 6e5]]
    spec["parameters"]["mass"]["values"] = [5e5]
    with pytest.raises(ConfigError, match="one length"):
        sweep_points(spec)


def test_paramspace_point_names_keep_yaml_types():
    space = Paramspace(sweep_points(_spec()), filename_params="*")
    names = list(space.instance_patterns)
    assert names[0] == "ramp_s~10_mass~500000.0"
    assert len(set(names)) == 6
    mods = {module_name("demo", n) for n in names}
    assert len(mods) == 6 and all(m.isidentifier() for m in mods)


def test_point_config_sets_keys_on_a_copy(base_config):
    cfg = validate_config(base_config)
    point = point_config(cfg, _spec(), {"ramp_s": 10, "mass": 6e5})
    assert point["tests"]["gradual"]["ramp_s"] == 10
    assert point["tmd"]["mass"] == 6e5
    assert point["sweeps"] == {}
    assert cfg["tmd"]["mass"] != 6e5  # base untouched
    assert point["tests"]["storm"] == cfg["tests"]["storm"]


def test_config_value_errors_name_the_key(base_config):
    with pytest.raises(ConfigError, match="'tests.gradual' has no key 'ramp'"):
        get_config_value(base_config, "tests.gradual.ramp")
    with pytest.raises(ConfigError, match="whole section"):
        set_config_value(base_config, "tests.gradual", 3)


def _sweep_errors(base_config, spec):
    base_config["sweeps"] = {"s1": spec}
    with pytest.raises(ConfigError) as info:
        validate_config(base_config)
    return str(info.value)


def test_validation_rejects_unknown_key(base_config):
    spec = _spec()
    spec["parameters"]["mass"]["key"] = "tmd.masss"
    msg = _sweep_errors(base_config, spec)
    assert "sweeps.s1.parameters.mass.key" in msg and "'tmd.masss'" in msg


def test_validation_rejects_a_point_with_an_invalid_value(base_config):
    spec = _spec()
    spec["parameters"]["ramp_s"]["values"] = [10, 7200]  # longer than a 1 h block
    msg = _sweep_errors(base_config, spec)
    assert "point ramp_s=7200" in msg and "tests.gradual.ramp_s" in msg


def test_validation_rejects_schema_violations(base_config):
    spec = _spec()
    del spec["parameters"]["mass"]["units"]
    assert "units" in _sweep_errors(base_config, spec)
    spec = _spec()
    spec["aggregate"]["file"] = "/abs/path.nc"
    assert "sweeps.s1.aggregate.file" in _sweep_errors(base_config, spec)


def test_shipped_configs_are_valid(repo):
    from fowtwin.config import load_config

    cfg = load_config(repo / "config" / "config.yaml")
    assert not any(s["active"] for s in cfg["sweeps"].values())  # example is off
    tiny = load_config(repo / "config" / "config.yaml", repo / "config" / "test.yaml")
    active = [n for n, s in tiny["sweeps"].items() if s["active"]]
    assert active, "config/test.yaml needs an active sweep for the workflow tests"


def _point_files(tmp_path, rows, shift=0.0):
    rng = np.random.default_rng(7)
    base = rng.normal(size=50)
    paths = []
    for i, row in enumerate(rows):
        ds = xr.Dataset(
            {
                "x": (
                    "time",
                    base * row["ramp_s"] + row["mass"] * 1e-5 + shift,
                    {"units": "m", "long_name": "test signal"},
                )
            },
            coords={
                "time": ("time", np.arange(50.0), {"units": "s", "long_name": "t"})
            },
        )
        paths.append(write_dataset(ds, tmp_path / f"p{i}.nc"))
    return paths


def test_grid_aggregate_puts_each_point_at_its_coordinates(tmp_path):
    rows = sweep_points(_spec()).to_dict("records")
    paths = _point_files(tmp_path, rows)
    ds = aggregate_points(paths, rows, PARAMS, variables=["x"], statistic="mean")
    assert ds["x"].dims == ("ramp_s", "mass", "time")
    assert ds["ramp_s"].values.tolist() == [10, 30]
    assert ds["mass"].attrs == {"units": "kg", "long_name": "swept config key tmd.mass"}
    for row, path in zip(rows, paths, strict=True):
        one = xr.load_dataset(path)["x"]
        got = ds["x"].sel(ramp_s=row["ramp_s"], mass=row["mass"])
        np.testing.assert_array_equal(got.values, one.values)
        assert float(ds["x_mean"].sel(ramp_s=row["ramp_s"], mass=row["mass"])) == (
            pytest.approx(float(one.mean()))
        )
    assert ds["point"].sel(ramp_s=30, mass=6e5).item() == "ramp_s~30_mass~600000.0"
    write_dataset(ds, tmp_path / "agg.nc")  # units and long_names complete
    back = xr.load_dataset(tmp_path / "agg.nc")
    xr.testing.assert_identical(back["x"], ds["x"])


def test_zip_aggregate_has_point_dimension(tmp_path):
    spec = _spec(combine="zip")
    spec["parameters"]["mass"]["values"] = [5e5, 6e5]
    rows = sweep_points(spec).to_dict("records")
    ds = aggregate_points(
        _point_files(tmp_path, rows),
        rows,
        spec["parameters"],
        variables=["x"],
        combine="zip",
        statistic="rms",
    )
    assert ds["x"].dims == ("point", "time")
    assert ds["mass"].dims == ("point",)
    assert ds["x_rms"].attrs["units"] == "m"
    expected = np.sqrt((ds["x"].isel(point=1) ** 2).mean())
    assert float(ds["x_rms"].isel(point=1)) == pytest.approx(float(expected))


def test_aggregate_refuses_points_on_different_coordinates(tmp_path):
    rows = sweep_points(_spec()).to_dict("records")
    paths = _point_files(tmp_path, rows)
    odd = xr.load_dataset(paths[2]).assign_coords(time=np.arange(50.0) + 1)
    odd["time"].attrs = {"units": "s", "long_name": "t"}
    write_dataset(odd, paths[2])
    with pytest.raises(DatasetError, match="p2.nc: coordinate 'time'"):
        aggregate_points(paths, rows, PARAMS, variables=["x"])


def test_aggregate_refuses_parameter_named_like_a_dimension(tmp_path):
    rows = [{"time": 1}, {"time": 2}]
    params = {"time": {"key": "a.b", "values": [1, 2], "units": "s"}}
    paths = _point_files(tmp_path, [{"ramp_s": 1, "mass": 0}] * 2)
    with pytest.raises(DatasetError, match="clashes"):
        aggregate_points(paths, rows, params, variables=["x"])
