"""Determinism (issue 8): same config twice gives the same bytes; a changed seed changes trains.

tests/workflow/test_smoke.py compares ``--cores 1`` with ``--cores 2`` on the whole tiny DAG;
here two independent work dirs run the same small target set (two block trains, the storm
test train and the first checkpoint of a GA chain on it) and every results file must be
byte-identical. A third run changes ``waves.seeds`` and the storm test's ``seed``: the trains
of the changed seeds differ, the train of the unchanged seed keeps its samples (a seed's train
does not depend on the other seeds), and the GA, fed another test train, moves elsewhere.
"""

import hashlib

import numpy as np
import pytest
import xarray as xr

from .conftest import TINY, run_snakemake

pytestmark = pytest.mark.slow

TARGETS = [
    "results/waves/trains/SS1_seed1_1h.nc",
    "results/waves/trains/SS4_seed2_1h.nc",
    "results/waves/test_storm.nc",
    "results/ga/detection_cssc_storm/gen002.nc",
]
CHANGED = """\
waves: {seeds: [3, 2]}
lookup: {seed: 3}            # must be one of waves.seeds
tests: {storm: {seed: 13}}
"""


def _digests(root):
    return {
        str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted((root / "results").rglob("*"))
        if p.is_file()
    }


def _values(path, name):
    with xr.open_dataset(path) as ds:
        return ds[name].values.copy()


def test_same_config_twice_identical_and_changed_seed_changes_trains(tmp_path):
    a, b, c = tmp_path / "a", tmp_path / "b", tmp_path / "c"
    for wd in (a, b):
        run_snakemake(wd, "--configfile", str(TINY), "--cores", "2", *TARGETS)
    da, db = _digests(a), _digests(b)
    assert set(TARGETS) <= da.keys() and da.keys() == db.keys()
    assert not [k for k in da if da[k] != db[k]], "two runs of one config differ"

    changed = tmp_path / "changed.yaml"
    changed.write_text(CHANGED)
    targets_c = [t.replace("SS1_seed1", "SS1_seed3") for t in TARGETS]
    run_snakemake(
        c, "--configfile", str(TINY), str(changed), "--cores", "2", *targets_c
    )
    # a changed wave seed gives another train of the same sea state
    old = _values(a / TARGETS[0], "Wave1Elev")
    new = _values(c / targets_c[0], "Wave1Elev")
    assert old.shape == new.shape and not np.allclose(old, new)
    assert np.std(new) == pytest.approx(np.std(old), rel=0.2)  # same sea state
    # the unchanged seed keeps its samples exactly
    np.testing.assert_array_equal(
        _values(a / TARGETS[1], "Wave1Elev"), _values(c / targets_c[1], "Wave1Elev")
    )
    # a changed test seed changes the test train, and the GA that tunes on it
    assert not np.allclose(
        _values(a / TARGETS[2], "Wave1Elev"), _values(c / targets_c[2], "Wave1Elev")
    )
    with (
        xr.open_dataset(a / TARGETS[3]) as ga_a,
        xr.open_dataset(c / targets_c[3]) as ga_c,
    ):
        fitness = [n for n in ga_a.data_vars if "fitness" in n]
        assert fitness, list(ga_a.data_vars)
        assert any(not np.array_equal(ga_a[n].values, ga_c[n].values) for n in fitness)
