"""Snakemake script: simulate every case file of one test with the configured engine."""

from fowtwin.logs import script_logger
from fowtwin.workflow.engines import simulate_cases

script_logger(snakemake.log[0])
inputs = dict(snakemake.input.items())
simulate_cases(
    inputs.pop("cases"),
    snakemake.output.runs,
    engine=snakemake.params.engine,
    settings=snakemake.params.settings,
    files=inputs,
    provenance=snakemake.params.provenance,
)
