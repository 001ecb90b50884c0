"""Snakemake script: the case file of one validation case (fowtwin.validation.cases)."""

from fowtwin.engines import case_to_dataset
from fowtwin.io import write_dataset
from fowtwin.logs import script_logger
from fowtwin.validation import validation_case

log = script_logger(snakemake.log[0])
p = snakemake.params
case = validation_case(
    snakemake.wildcards.vcase,
    p.validation,
    p.sea_states,
    p.synthesis,
    tmd_mass=p.tmd_mass,
)
log.info("validation case %s: id %s", case.name, case.case_id)
write_dataset(case_to_dataset(case), snakemake.output.case, provenance=p.provenance)
