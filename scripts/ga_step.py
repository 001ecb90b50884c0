"""Snakemake script: write checkpoint generation g of one GA problem (fowtwin.ga).

batch mode: advance from the previous checkpoint; scatter mode: gather the children's jobs.
"""

from fowtwin.ga import run_step
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
run_step(
    **dict(snakemake.params.items()),
    inputs=dict(snakemake.input.items()),
    output=snakemake.output.checkpoint,
)
