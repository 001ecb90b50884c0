"""Snakemake script: one detector over one test with its GA-tuned parameters."""

from fowtwin.detection import run_detection
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
p = snakemake.params
run_detection(
    snakemake.input.train,
    snakemake.input.best,
    snakemake.output.detection,
    scheme=p.scheme,
    test=p.test,
    update_interval_s=p.update_interval_s,
    forecast=p.forecast,
    min_waves=p.min_waves,
    provenance=p.provenance,
)
