"""Workflow entry of the characterization stage: the tests on the model in one job (file in,
file out): the static position (Table 6), the mooring offset test (fig 12) and the free decays
with the TMDs locked (fig 13)."""

from __future__ import annotations

import numpy as np

from fowtwin.characterization import (
    free_decay_dataset,
    mooring_offset_test,
    static_table,
)
from fowtwin.io import read_dataset, write_dataset, write_table
from fowtwin.plots import save_figure
from fowtwin.plots.characterization import fig12_mooring_offset, fig13_free_decay
from fowtwin.workflow.engines import surrogate_engine_attrs

__all__ = ["run_characterization_tests"]


def run_characterization_tests(
    model, outputs, *, offset, free_decay, deck_dir=None, provenance
):
    """Run the static, offset and free-decay tests on the model and write their files.

    Parameters
    ----------
    model : path-like
        ``results/model/surrogate.nc``.
    outputs : Mapping
        Paths ``csv``, ``md`` (Table 6), ``offset``, ``decay`` (datasets), ``fig12``,
        ``fig13`` (figures).
    offset : Mapping
        ``characterization.offset``: ``max_m`` [m] and ``n`` offsets from ``-max_m`` to
        ``max_m``.
    free_decay : Mapping
        ``characterization.free_decay``: ``heave_m`` [m], ``pitch_deg`` [degree],
        ``duration_s`` [s], ``dt`` [s].
    deck_dir : str, optional
        Base deck folder (``None``: rosco's deck), for the mooring file.
    provenance : Mapping
        ``static``, ``offset``, ``decay``: each output's provenance attrs; the surrogate's
        ``engine`` and ``engine_version`` are added.
    """
    engine = surrogate_engine_attrs(model)
    ds = read_dataset(model, required=["equilibrium"])  # read once for the three tests
    table = static_table(ds)
    write_table(
        table,
        outputs["csv"],
        md_path=outputs["md"],
        provenance={**provenance["static"], **engine},
    )
    offsets = np.linspace(-offset["max_m"], offset["max_m"], offset["n"])
    offset_ds = mooring_offset_test(ds, offsets, deck_dir=deck_dir)
    write_dataset(
        offset_ds, outputs["offset"], provenance={**provenance["offset"], **engine}
    )
    decay_ds = free_decay_dataset(
        ds,
        heave_amplitude=free_decay["heave_m"],
        pitch_amplitude=free_decay["pitch_deg"],
        duration=free_decay["duration_s"],
        dt=free_decay["dt"],
    )
    write_dataset(
        decay_ds, outputs["decay"], provenance={**provenance["decay"], **engine}
    )
    save_figure(fig12_mooring_offset(read_dataset(outputs["offset"])), outputs["fig12"])
    save_figure(fig13_free_decay(read_dataset(outputs["decay"])), outputs["fig13"])
