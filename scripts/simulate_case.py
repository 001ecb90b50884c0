"""Snakemake script: simulate one case file with the configured engine."""

from fowtwin.engines import case_from_dataset, get_engine
from fowtwin.io import read_dataset, write_dataset
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
case = case_from_dataset(read_dataset(snakemake.input.case))
# the engine's file inputs besides the case (the surrogate's model=) are settings too
files = {k: v for k, v in snakemake.input.items() if k != "case"}
engine = get_engine(snakemake.params.engine, **snakemake.params.settings, **files)
write_dataset(
    engine.simulate(case), snakemake.output.run, provenance=snakemake.params.provenance
)
