"""Snakemake script: the surrogate/OpenFAST comparison table and figures."""

from fowtwin.logs import script_logger
from fowtwin.workflow import run_validation_compare

script_logger(snakemake.log[0])
run_validation_compare(
    dict(zip(snakemake.params.cases, snakemake.input.references, strict=True)),
    dict(zip(snakemake.params.cases, snakemake.input.runs, strict=True)),
    snakemake.output,
    validation=snakemake.params.validation,
    provenance=snakemake.params.provenance,
)
