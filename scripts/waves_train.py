"""Snakemake script: the trains of one sea-state block and seed, one file per duration."""

from fowtwin.io import write_dataset
from fowtwin.logs import script_logger
from fowtwin.waves import sea_state_trains

script_logger(snakemake.log[0])
w, p = snakemake.wildcards, snakemake.params
trains = sea_state_trains(
    w.sea_state, p.spec, seed=int(w.seed), durations=p.durations, **p.synthesis
)
for label, path in zip(p.durations, snakemake.output.trains, strict=True):
    write_dataset(trains[label], path, provenance=p.provenance)
