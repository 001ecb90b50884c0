"""Snakemake script: the trains of every sea-state block for one seed, one file per block
and duration."""

from fowtwin.io import write_dataset
from fowtwin.logs import script_logger
from fowtwin.waves import sea_state_trains

script_logger(snakemake.log[0])
p = snakemake.params
paths = iter(snakemake.output.trains)  # in the rule's order: block, then duration
for name, spec in p.sea_states.items():
    trains = sea_state_trains(
        name,
        spec,
        seed=int(snakemake.wildcards.seed),
        durations=p.durations,
        **p.synthesis,
    )
    for label in p.durations:
        write_dataset(trains[label], next(paths), provenance=p.provenance)
