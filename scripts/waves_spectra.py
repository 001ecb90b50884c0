"""Snakemake script: JONSWAP spectra of every sea-state block -> spectra.nc."""

from fowtwin.io import write_dataset
from fowtwin.logs import script_logger
from fowtwin.waves import spectra_dataset

script_logger(snakemake.log[0])
ds = spectra_dataset(snakemake.params.sea_states, **snakemake.params.spectrum)
write_dataset(ds, snakemake.output.spectra, provenance=snakemake.params.provenance)
