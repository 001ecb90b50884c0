"""Snakemake script: the linear DSWP of one test at every detector update, and its error."""

from fowtwin.logs import script_logger
from fowtwin.workflow.forecast import write_forecast

script_logger(snakemake.log[0])
i, p = snakemake.input, snakemake.params
write_forecast(
    snakemake.output.forecast,
    train=i.train,
    probe=i.probe,
    spec=p.spec,
    sea_states=p.sea_states,
    synthesis=p.synthesis,
    settings=p.settings,
    update_interval_s=p.update_interval_s,
    provenance=p.provenance,
)
