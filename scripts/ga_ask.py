"""Snakemake script: propose the children of generation g of a scatter-mode GA problem."""

from fowtwin.ga import run_ask_step
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
run_ask_step(
    **dict(snakemake.params.items()),
    checkpoint=snakemake.input.get("checkpoint"),
    output=snakemake.output.ask,
)
