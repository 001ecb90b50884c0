"""Snakemake script: evaluate one child of a scatter-mode GA generation (one job each)."""

from fowtwin.ga import run_individual_step
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
inputs = dict(snakemake.input.items())
run_individual_step(
    **dict(snakemake.params.items()),
    ask_path=inputs.pop("ask"),
    evaluator_inputs=inputs,
    output=snakemake.output.individual,
)
