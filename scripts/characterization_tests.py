"""Snakemake script: static position (Table 6), mooring offset test and free decays of the
model with locked TMDs, and figs 12-13."""

import numpy as np

from fowtwin.characterization import (
    free_decay_dataset,
    mooring_offset_test,
    static_table,
)
from fowtwin.io import read_dataset, write_dataset, write_table
from fowtwin.logs import script_logger
from fowtwin.plots import save_figure
from fowtwin.plots.characterization import fig12_mooring_offset, fig13_free_decay
from fowtwin.workflow import surrogate_engine_attrs

script_logger(snakemake.log[0])
model, p, o = snakemake.input.model, snakemake.params, snakemake.output
engine = surrogate_engine_attrs(model)

table = static_table(read_dataset(model, required=["equilibrium"]))
prov = {**p.static_provenance, **engine}
write_table(table, o.csv, md_path=o.md, provenance=prov)

offsets = np.linspace(-p.offset["max_m"], p.offset["max_m"], p.offset["n"])
ds = mooring_offset_test(read_dataset(model), offsets, deck_dir=p.deck_dir)
write_dataset(ds, o.offset, provenance={**p.offset_provenance, **engine})

fd = p.free_decay
ds = free_decay_dataset(
    model,
    heave_amplitude=fd["heave_m"],
    pitch_amplitude=fd["pitch_deg"],
    duration=fd["duration_s"],
    dt=fd["dt"],
)
write_dataset(ds, o.decay, provenance={**p.decay_provenance, **engine})

save_figure(fig12_mooring_offset(read_dataset(o.offset)), o.fig12)
save_figure(fig13_free_decay(read_dataset(o.decay)), o.fig13)
