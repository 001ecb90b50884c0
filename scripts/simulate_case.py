"""Snakemake script: simulate one case file with the configured engine."""

from fowtwin.engines import case_from_dataset, get_engine
from fowtwin.io import read_dataset, write_dataset
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
case = case_from_dataset(read_dataset(snakemake.input.case))
options = dict(snakemake.params.options)
if snakemake.input.model:  # the surrogate engine takes its model file
    options["model"] = snakemake.input.model[0]
ds = get_engine(snakemake.params.engine).simulate(case, **options)
write_dataset(ds, snakemake.output.run, provenance=snakemake.params.provenance)
