"""Reliability: corrupt or truncated input files are reported as such (issue 8).

netCDF datasets (``fowtwin.io.read_dataset``, used by every script) and the files of a base
deck (the surrogate's model builder ``fowtwin.model`` and the OpenFAST deck writer
``fowtwin.engines.openfast_deck``) that are truncated or garbage must raise the project's own
error naming the file and what is wrong, never a bare library exception. The deck is a copy of
rosco's deck made of symbolic links, with only the damaged file a real (truncated) file.
"""

import os

import numpy as np
import pytest
import xarray as xr

from fowtwin.deck import base_deck_dir, failing_file
from fowtwin.errors import DatasetError, DeckError
from fowtwin.io import read_dataset, write_dataset

ROOT = "IEA-15-240-RWT-UMaineSemi"


def linked_deck(dest):
    """A copy of rosco's deck made of symbolic links: the deck folder, its sibling turbine
    folder and the files beside them (the StC files of the hull TMDs)."""
    src = base_deck_dir()
    dest.mkdir(parents=True, exist_ok=True)
    for p in src.parent.iterdir():
        if p.is_file():
            os.symlink(p, dest / p.name)
    for folder in (src, src.parent / "IEA-15-240-RWT"):
        for p in folder.rglob("*"):
            if p.is_file():
                q = dest / folder.name / p.relative_to(folder)
                q.parent.mkdir(parents=True, exist_ok=True)
                os.symlink(p, q)
    return dest / src.name


def truncate(path, fraction=0.5):
    data = path.read_bytes()
    path.unlink()  # replace the link by a damaged real file
    path.write_bytes(data[: int(len(data) * fraction)])


# --- netCDF ---------------------------------------------------------------------------------


@pytest.fixture
def good_nc(tmp_path):
    t = np.arange(0.0, 200.0, 0.5)
    ds = xr.Dataset(
        {"Wave1Elev": ("time", np.sin(t))}, coords={"time": t}
    )  # registry units applied by write_dataset
    path = tmp_path / "train.nc"
    write_dataset(ds, path)
    return path


@pytest.mark.parametrize("fraction", [0.0, 0.1, 0.5, 0.95])
def test_truncated_netcdf_names_file(good_nc, fraction):
    data = good_nc.read_bytes()
    good_nc.write_bytes(data[: int(len(data) * fraction)])
    with pytest.raises(DatasetError, match="not a readable netCDF file") as info:
        read_dataset(good_nc)
    assert str(good_nc) in str(info.value) and "truncated or corrupt" in str(info.value)


def test_garbage_and_wrong_format_netcdf_names_file(tmp_path):
    for name, content in (
        ("text.nc", b"time,Wave1Elev\n0,1\n"),
        ("zeros.nc", bytes(4096)),
    ):
        path = tmp_path / name
        path.write_bytes(content)
        with pytest.raises(DatasetError, match=f"{name}: not a readable netCDF"):
            read_dataset(path)


def test_netcdf_with_a_flipped_byte_in_the_data_is_reported(good_nc):
    """HDF5 checksums/zlib: damage inside the compressed chunk is found on reading."""
    data = bytearray(good_nc.read_bytes())
    ds = xr.load_dataset(good_nc)
    try:
        for k in range(len(data) // 3, len(data) // 3 + 64):
            data[k] ^= 0xFF
        good_nc.write_bytes(bytes(data))
        read = read_dataset(good_nc)
    except DatasetError as err:
        assert str(good_nc) in str(err)
        return
    # a flipped byte in unused header padding may be harmless; then the data is intact
    np.testing.assert_array_equal(read["Wave1Elev"].values, ds["Wave1Elev"].values)


def test_missing_file_and_missing_variable(tmp_path, good_nc):
    with pytest.raises(DatasetError, match="no such file"):
        read_dataset(tmp_path / "absent.nc")
    with pytest.raises(
        DatasetError, match=r"train.nc: missing variable\(s\) \['PtfmPitch'\]"
    ):
        read_dataset(good_nc, required=["PtfmPitch"])


def test_scripts_read_inputs_through_read_dataset(repo):
    """No workflow script opens a netCDF file with a bare xarray call."""
    offenders = [
        p.name
        for p in (repo / "scripts").glob("*.py")
        if "open_dataset(" in p.read_text() or "load_dataset(" in p.read_text()
    ]
    assert not offenders, offenders


# --- deck files -----------------------------------------------------------------------------

DECK_FILES = [
    f"{ROOT}_ElastoDyn.dat",
    f"{ROOT}_ElastoDyn_tower.dat",
    f"{ROOT}_HydroDyn.dat",
    f"{ROOT}_SeaState.dat",
]


@pytest.mark.parametrize("name", DECK_FILES)
def test_truncated_deck_file_names_it_in_the_model_builder(tmp_path, name):
    from fowtwin.deck import read_deck

    deck = linked_deck(tmp_path)
    truncate(deck / name)
    with pytest.raises(DeckError, match="truncated or malformed deck file") as info:
        read_deck(deck)
    assert str(info.value).startswith(str(deck / name)), str(info.value)


@pytest.mark.parametrize(
    ("ext", "reader"),
    [(".hst", "read_wamit_hst"), (".1", "read_wamit_1"), (".3", "read_wamit_3")],
)
@pytest.mark.parametrize("fraction", [0.5, 0.0])
def test_truncated_wamit_file_names_it(tmp_path, ext, reader, fraction):
    from fowtwin.model import wamit as model

    src = base_deck_dir() / "HydroData" / f"{ROOT}{ext}"
    path = tmp_path / src.name
    data = src.read_bytes()
    cut = int(len(data) * fraction)
    path.write_bytes(data[: cut + 7] if cut else b"")  # mid-row, or empty
    kwargs = {"rho": 1025.0} if ext == ".1" else {"rho": 1025.0, "g": 9.80665}
    with pytest.raises(DeckError, match="truncated or malformed WAMIT") as info:
        getattr(model, reader)(path, **kwargs)
    assert str(path) in str(info.value)


def test_intact_wamit_files_still_read():
    from fowtwin.model import wamit as model

    root = base_deck_dir() / "HydroData" / ROOT
    c = model.read_wamit_hst(f"{root}.hst", rho=1025.0, g=9.80665)
    assert c[2, 2] > 0 and c[4, 4] != 0
    assert model.read_wamit_1(f"{root}.1", rho=1025.0)["A"].shape[1:] == (6, 6)


@pytest.mark.parametrize("name", [f"{ROOT}_ElastoDyn.dat", f"{ROOT}_ServoDyn.dat"])
def test_truncated_deck_file_names_it_in_the_openfast_deck_writer(tmp_path, name):
    from fowtwin.engines.openfast_deck import base_deck

    deck = linked_deck(tmp_path)
    truncate(deck / name)
    with pytest.raises(DeckError, match="truncated or malformed deck file") as info:
        base_deck(str(deck), None)
    assert str(info.value).startswith(str(deck / name)), str(info.value)


def test_failing_file_finds_the_open_file(tmp_path):
    path = tmp_path / "input.dat"
    path.write_text("1\n")

    def parse():
        with open(path) as f:
            return [line.split()[3] for line in f]

    with pytest.raises(IndexError) as info:
        parse()
    assert failing_file(info.value) == str(path)
    assert failing_file(ValueError("no traceback")) is None
