"""Snakemake script: propose the children of generation g of a scatter-mode GA problem."""

from fowtwin.ga import run_ask_step
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
p = snakemake.params
run_ask_step(problem=p.problem, name=p.name, generation=p.generation,
             output=snakemake.output.ask, checkpoint=snakemake.input.get("checkpoint"),
             provenance=p.provenance)
