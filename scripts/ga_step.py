"""Snakemake script: write checkpoint generation g of one GA problem (fowtwin.ga).

batch mode: advance from the previous checkpoint; scatter mode: gather the children's jobs.
"""

from fowtwin.ga import run_step
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
p = snakemake.params
run_step(mode=p.mode, name=p.name, problem=p.problem, evaluator=p.evaluator,
         generation=p.generation, output=snakemake.output.checkpoint,
         inputs=dict(snakemake.input.items()), options=p.options, provenance=p.provenance)
