"""Snakemake script: the damping lookup table (Table 4) from the lookup GA results."""

from fowtwin.io import read_dataset, write_dataset, write_table
from fowtwin.logs import script_logger
from fowtwin.lookup import build_lookup

script_logger(snakemake.log[0])
names = snakemake.params.sea_states
best = {s: read_dataset(p) for s, p in zip(names, snakemake.input.best, strict=True)}
trains = {
    s: read_dataset(p) for s, p in zip(names, snakemake.input.trains, strict=True)
}
table = build_lookup(best, trains, mass=snakemake.params.mass)
write_dataset(table, snakemake.output.lookup, provenance=snakemake.params.provenance)
write_table(table.to_dataframe().reset_index(), snakemake.output.zeta)
