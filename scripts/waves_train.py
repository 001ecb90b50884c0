"""Snakemake script: one sea-state block train for one seed and duration."""

from fowtwin.io import write_dataset
from fowtwin.logs import script_logger
from fowtwin.waves import sea_state_train

script_logger(snakemake.log[0])
w = snakemake.wildcards
ds = sea_state_train(
    w.sea_state,
    snakemake.params.spec,
    seed=int(w.seed),
    duration=snakemake.params.duration,
    **snakemake.params.synthesis,
)
write_dataset(ds, snakemake.output.train, provenance=snakemake.params.provenance)
