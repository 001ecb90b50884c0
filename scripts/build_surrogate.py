"""Snakemake script: the surrogate model from the base deck -> results/model/surrogate.nc."""

from fowtwin.io import write_dataset
from fowtwin.logs import script_logger
from fowtwin.model.build import build_model

script_logger(snakemake.log[0])
p = snakemake.params
ds = build_model(p.deck_dir, tmd_mass=p.tmd_mass, stc_files=p.stc_files, **p.surrogate)
write_dataset(ds, snakemake.output.model, provenance=p.provenance)
