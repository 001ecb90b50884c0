"""Snakemake script: every detector over one test with its GA-tuned parameters."""

from fowtwin.logs import script_logger
from fowtwin.workflow import tuned_scheme
from fowtwin.workflow.detection import run_detection

script_logger(snakemake.log[0])
p = snakemake.params
best = dict(zip(p.ga_schemes, snakemake.input.best, strict=True))
for scheme, output in zip(p.schemes, snakemake.output.detections, strict=True):
    run_detection(
        snakemake.input.train,
        best[tuned_scheme(scheme)],
        output,
        scheme=scheme,
        test=snakemake.wildcards.test,
        update_interval_s=p.update_interval_s,
        forecast=p.forecast,
        min_waves=p.min_waves,
        provenance=p.provenance,
    )
