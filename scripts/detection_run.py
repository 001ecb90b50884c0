"""Snakemake script: every detector over one test with its GA-tuned parameters."""

from fowtwin.forecast.fssc import forecast_source
from fowtwin.logs import script_logger
from fowtwin.workflow import tuned_scheme
from fowtwin.workflow.detection import run_detection

script_logger(snakemake.log[0])
i, p = snakemake.input, snakemake.params
best = dict(zip(p.ga_schemes, i.best, strict=True))
for scheme, output in zip(p.schemes, snakemake.output.detections, strict=True):
    spec = p.specs[scheme]
    run_detection(
        i.train,
        best[tuned_scheme(scheme)],
        output,
        scheme=spec["detector"],
        name=scheme,
        test=snakemake.wildcards.test,
        update_interval_s=p.update_interval_s,
        forecast=forecast_source(spec["forecast"], i.forecast, i.train),
        fixed_genes=spec["fixed"],
        min_waves=p.min_waves,
        provenance=p.provenance,
    )
