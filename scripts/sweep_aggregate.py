"""Snakemake script: merge one output of every sweep point into results/sweeps/{name}.nc."""

from fowtwin.io import write_dataset
from fowtwin.logs import script_logger
from fowtwin.sweeps import aggregate_points

script_logger(snakemake.log[0])
p, agg = snakemake.params, snakemake.params.aggregate
ds = aggregate_points(
    snakemake.input.points,
    p.values,
    p.parameters,
    points=p.points,
    variables=agg["variables"],
    combine=p.combine,
    statistic=agg["statistic"],
)
write_dataset(ds, snakemake.output.dataset, provenance=p.provenance)
