"""netCDF I/O: lossless round trips, registry attributes, provenance, atomicity, clear errors."""

import hashlib

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from fowtwin import io
from fowtwin.errors import DatasetError


@pytest.fixture
def ds():
    rng = np.random.default_rng(7)
    t = np.arange(100) * 0.1
    return xr.Dataset(
        {
            "Wave1Elev": ("time", rng.normal(size=100)),
            "block": ("time", np.arange(100, dtype=np.int32) % 3),
            "Hs": ("sea_state", [3.1, 6.3]),
        },
        coords={"time": t, "sea_state": ["SS1", "SS2"]},
    )


def test_round_trip_identical(ds, tmp_path):
    prov = io.provenance("waves", {"dt": 0.1})
    io.write_dataset(ds, tmp_path / "a.nc", provenance=prov)
    back = io.read_dataset(tmp_path / "a.nc")
    np.testing.assert_array_equal(back["Wave1Elev"].values, ds["Wave1Elev"].values)
    assert back["Wave1Elev"].dtype == ds["Wave1Elev"].dtype
    assert list(back["sea_state"].values) == ["SS1", "SS2"]
    assert back["Wave1Elev"].attrs["units"] == "m"
    assert back["time"].attrs["units"] == "s"
    assert back.attrs["config_sha256"] == prov["config_sha256"]
    again = tmp_path / "b.nc"
    io.write_dataset(back, again, provenance=prov)
    xr.testing.assert_identical(io.read_dataset(again), back)


def test_same_data_same_bytes(ds, tmp_path):
    prov = io.provenance("waves", {"dt": 0.1})
    io.write_dataset(ds, tmp_path / "a.nc", provenance=prov)
    io.write_dataset(ds, tmp_path / "b.nc", provenance=prov)
    digest = [
        hashlib.sha256((tmp_path / n).read_bytes()).hexdigest()
        for n in ("a.nc", "b.nc")
    ]
    assert digest[0] == digest[1]


def test_config_sha_depends_on_values_not_order():
    assert io.config_sha256({"a": 1, "b": 2}) == io.config_sha256({"b": 2, "a": 1})
    assert io.config_sha256({"a": 1}) != io.config_sha256({"a": 2})


def test_unknown_variable_without_units_refused(ds, tmp_path):
    bad = ds.assign(mystery=("time", np.zeros(100)))
    with pytest.raises(DatasetError, match="mystery"):
        io.write_dataset(bad, tmp_path / "x.nc")
    assert not list(tmp_path.iterdir())  # nothing left behind


def test_contradicting_units_refused(ds, tmp_path):
    ds["Wave1Elev"].attrs["units"] = "cm"
    with pytest.raises(DatasetError, match="registry says 'm'"):
        io.write_dataset(ds, tmp_path / "x.nc")


def test_complex_refused(ds, tmp_path):
    bad = ds.assign(rao=("time", np.ones(100) * 1j, {"units": "1", "long_name": "x"}))
    with pytest.raises(DatasetError, match="complex"):
        io.write_dataset(bad, tmp_path / "x.nc")


def test_failed_write_keeps_previous_file(ds, tmp_path, monkeypatch):
    path = tmp_path / "keep.nc"
    io.write_dataset(ds, path)
    before = path.read_bytes()

    def boom(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", boom)
    with pytest.raises(RuntimeError, match="disk full"):
        io.write_dataset(ds.assign(Wave1Elev=ds["Wave1Elev"] * 2), path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.nc"]


def test_read_missing_variable_names_it(ds, tmp_path):
    io.write_dataset(ds, tmp_path / "a.nc")
    with pytest.raises(DatasetError, match="PtfmPitch"):
        io.read_dataset(tmp_path / "a.nc", required=["PtfmPitch"])


@pytest.mark.parametrize("damage", ["truncate", "garbage", "missing"])
def test_read_corrupt_file_names_file(ds, tmp_path, damage):
    path = tmp_path / "c.nc"
    io.write_dataset(ds, path)
    if damage == "truncate":
        path.write_bytes(path.read_bytes()[:200])
    elif damage == "garbage":
        path.write_bytes(b"not a netcdf file at all" * 10)
    else:
        path.unlink()
    with pytest.raises(DatasetError, match="c.nc"):
        io.read_dataset(path)


def test_read_stack(ds, tmp_path):
    paths = {}
    for i, ss in enumerate(["SS1", "SS2"]):
        for seed in (1, 2):
            p = tmp_path / f"{ss}_{seed}.nc"
            io.write_dataset(ds.assign(Wave1Elev=ds["Wave1Elev"] + 10 * i + seed), p)
            paths[(ss, seed)] = p
    stacked = io.read_stack(paths, variable="Wave1Elev", dims=("sea_state", "seed"))
    assert stacked.dims == ("sea_state", "seed", "time")
    np.testing.assert_allclose(
        stacked.sel(sea_state="SS2", seed=1), ds["Wave1Elev"] + 11
    )


def test_write_table(tmp_path):
    df = pd.DataFrame({"scheme": ["CSSC"], "P1": [3533.4]})
    io.write_table(df, tmp_path / "t.csv", md_path=tmp_path / "t.md")
    assert pd.read_csv(tmp_path / "t.csv")["P1"].iloc[0] == pytest.approx(
        3533.4, rel=1e-3
    )
    assert "| scheme | P1 |" in (tmp_path / "t.md").read_text()


def test_yaml_text_builds_what_pyyaml_builds():
    """The libyaml parser gives the same values as ``yaml.safe_load`` on every YAML file of
    the package and the repository's configs, and names the line of a broken document."""
    import glob
    from importlib.resources import files

    import yaml

    from fowtwin import yaml_text

    package = files("fowtwin")
    paths = [package / "variables.yaml", package / "schema.yaml"]
    paths += [
        package / "openfast_templates" / n for n in ("common.yaml", "simplified.yaml")
    ]
    paths += sorted(glob.glob(str(io.Path(__file__).parents[1] / "config" / "*.yaml")))
    assert len(paths) > 5
    for p in paths:
        text = io.Path(p).read_text(encoding="utf-8")
        assert yaml_text.safe_load(text) == yaml.safe_load(text), p
    with pytest.raises(yaml_text.YAMLError, match="line 2"):
        yaml_text.safe_load("a: [1, 2\nb: 3\n")
    with pytest.raises(yaml_text.YAMLError):  # a safe loader builds no Python objects
        yaml_text.safe_load("!!python/object/apply:os.system ['true']")
