"""Snakemake script: one detector over one test with its GA-tuned parameters."""

from fowtwin.detection import run_detection
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
run_detection(
    snakemake.input.train,
    snakemake.input.best,
    snakemake.output.detection,
    **dict(snakemake.params.items()),
)
