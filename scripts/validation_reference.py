"""Snakemake script: the compact OpenFAST reference of one validation case, from this run
or from the committed copy (checked to be the configured case)."""

from fowtwin.engines import case_from_dataset
from fowtwin.io import read_dataset, write_dataset
from fowtwin.logs import script_logger
from fowtwin.validation import reference_for_case
from fowtwin.workflow import run_cpu_seconds

script_logger(snakemake.log[0])
case = case_from_dataset(read_dataset(snakemake.input.case))
source = snakemake.input.get("run") or snakemake.input.committed
start = 0.0 if case.name == "decay" else snakemake.params.lead_in_s
cpu = run_cpu_seconds(case.case_id) if snakemake.input.get("run") else None
ref = reference_for_case(
    read_dataset(source), case, source=source, start_s=start, cpu_s=cpu
)
write_dataset(ref, snakemake.output.reference, provenance=snakemake.params.provenance)
