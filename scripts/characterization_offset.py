"""Snakemake script: quasi-static mooring offset test -> offset.nc (fig 12 data)."""

import numpy as np

from fowtwin.characterization import mooring_offset_test
from fowtwin.io import read_dataset, write_dataset
from fowtwin.logs import script_logger
from fowtwin.workflow import surrogate_engine_attrs

script_logger(snakemake.log[0])
p = snakemake.params
offsets = np.linspace(-p.offset["max_m"], p.offset["max_m"], p.offset["n"])
ds = mooring_offset_test(
    read_dataset(snakemake.input.model), offsets, deck_dir=p.deck_dir
)
prov = {**p.provenance, **surrogate_engine_attrs(snakemake.input.model)}
write_dataset(ds, snakemake.output.offset, provenance=prov)
