"""Snakemake script: evaluate one child of a scatter-mode GA generation (one job each)."""

from fowtwin.ga import run_individual_step
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
p = snakemake.params
inputs = dict(snakemake.input.items())
run_individual_step(ask_path=inputs.pop("ask"), index=p.index, evaluator=p.evaluator,
                    output=snakemake.output.individual, evaluator_inputs=inputs,
                    evaluator_options=p.options, provenance=p.provenance)
