"""Snakemake script: the engine case file of one controller on one test."""

from fowtwin.engines import case_to_dataset
from fowtwin.io import read_dataset, write_dataset
from fowtwin.logs import script_logger
from fowtwin.schedule import run_case

script_logger(snakemake.log[0])
case = run_case(
    read_dataset(snakemake.input.test),
    read_dataset(snakemake.input.schedule),
    name=f"{snakemake.wildcards.controller}_{snakemake.wildcards.test}",
    **snakemake.params.run,
)
write_dataset(
    case_to_dataset(case), snakemake.output.case, provenance=snakemake.params.provenance
)
