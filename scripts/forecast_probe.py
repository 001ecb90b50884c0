"""Snakemake script: the upstream probe record of one test (virtual, or a measured file)."""

from fowtwin.logs import script_logger
from fowtwin.workflow.forecast import write_probe

script_logger(snakemake.log[0])
i, p = snakemake.input, snakemake.params
write_probe(
    snakemake.output.probe,
    test=snakemake.wildcards.test,
    spec=p.spec,
    sea_states=p.sea_states,
    synthesis=p.synthesis,
    model=i.model,
    probe=p.probe,
    record=i.get("record"),
    train=i.get("train"),
    provenance=p.provenance,
)
