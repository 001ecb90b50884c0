"""Snakemake script: one sea-state-varying test train (gradual, storm, ...)."""

from fowtwin.io import write_dataset
from fowtwin.logs import script_logger
from fowtwin.waves import test_train

script_logger(snakemake.log[0])
t = snakemake.params.test
ds = test_train(
    snakemake.params.sea_states,
    t["sequence"],
    t["block_s"],
    ramp_s=t["ramp_s"],
    seed=t["seed"],
    **snakemake.params.synthesis,
)
write_dataset(ds, snakemake.output.test, provenance=snakemake.params.provenance)
