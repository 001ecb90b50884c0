"""Snakemake script: the surrogate driven with one OpenFAST reference's elevation and K/C."""

from fowtwin.engines import get_engine
from fowtwin.io import read_dataset, write_dataset
from fowtwin.logs import script_logger
from fowtwin.validation.compare import surrogate_run

script_logger(snakemake.log[0])
ref = read_dataset(snakemake.input.reference)
engine = get_engine(
    "surrogate", model=snakemake.input.model, tmd_mass=snakemake.params.tmd_mass
)
run = surrogate_run(ref, engine)
run.attrs.update(case_name=ref.attrs.get("case_name", ""), case_id=ref.attrs["case_id"])
write_dataset(run, snakemake.output.run, provenance=snakemake.params.provenance)
