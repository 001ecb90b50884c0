"""Snakemake script: a whole one-step batch GA in one job (its checkpoints and best.nc)."""

from fowtwin.ga import run_chain
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
out, p = snakemake.output, snakemake.params
run_chain(
    problem=p.problem,
    name=p.name,
    evaluator=p.evaluator,
    checkpoints=dict(zip(p.generations, out.checkpoints, strict=True)),
    best=out.best,
    evaluator_inputs=dict(snakemake.input.items()),
    evaluator_options=p.options,
    provenance=p.provenance,
)
