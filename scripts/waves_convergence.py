"""Snakemake script: duration convergence e(t) (eq. 2) and Hs/Tp of 1 h vs 3 h records."""

from fowtwin.io import read_dataset, read_stack, write_dataset
from fowtwin.logs import script_logger
from fowtwin.waves import convergence_dataset

script_logger(snakemake.log[0])
p = snakemake.params
records = read_stack(
    dict(zip(p.train_keys, snakemake.input.trains, strict=True)),
    variable="Wave1Elev",
    dims=("sea_state", "seed"),
)
band = read_dataset(snakemake.input.spectra, required=["f_low", "f_high"])
ds = convergence_dataset(records, band["f_low"], band["f_high"], **p.convergence)
write_dataset(ds, snakemake.output.convergence, provenance=p.provenance)
