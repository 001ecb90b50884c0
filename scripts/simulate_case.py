"""Snakemake script: simulate one case file with the configured engine."""

from fowtwin.logs import script_logger
from fowtwin.workflow.engines import simulate_cases

script_logger(snakemake.log[0])
inputs = dict(snakemake.input.items())
simulate_cases(
    [inputs.pop("case")],
    [snakemake.output.run],
    engine=snakemake.params.engine,
    settings=snakemake.params.settings,
    files=inputs,
    provenance=snakemake.params.provenance,
)
