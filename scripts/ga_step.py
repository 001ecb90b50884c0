"""Snakemake script: advance one GA problem to checkpoint generation g (fowtwin.ga)."""

from fowtwin.ga import run_checkpoint_step
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
inputs = dict(snakemake.input.items())
run_checkpoint_step(
    name=snakemake.params.name,
    problem=snakemake.params.problem,
    evaluator=snakemake.params.evaluator,
    generation=snakemake.params.generation,
    output=snakemake.output.checkpoint,
    checkpoint=inputs.pop("checkpoint", None),
    evaluator_inputs=inputs,
    evaluator_options=snakemake.params.options,
    provenance=snakemake.params.provenance,
)
