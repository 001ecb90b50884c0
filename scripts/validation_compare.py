"""Snakemake script: the surrogate driven with each OpenFAST reference, the comparison
table and figures (fowtwin.workflow.run_validation_compare)."""

from fowtwin.logs import script_logger
from fowtwin.workflow import run_validation_compare

script_logger(snakemake.log[0])
p = snakemake.params
run_validation_compare(
    dict(zip(p.cases, snakemake.input.references, strict=True)),
    snakemake.input.model,
    snakemake.output,
    config={k: p[k] for k in ("validation", "sea_states", "synthesis", "tmd_mass")},
    provenance=p.provenance,
)
