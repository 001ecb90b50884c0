"""Snakemake script: RAOs, bin areas and controller ratios per block of one test, and its
Table 7 (energy-weighted bin ratios per sea state and DOF, every comparison)."""

from fowtwin.io import read_dataset, write_dataset, write_table
from fowtwin.logs import script_logger
from fowtwin.postpro import response_dataset, weighted_ratio, weighted_tables
from fowtwin.workflow import inherit_engine

script_logger(snakemake.log[0])
p, o = snakemake.params, snakemake.output
runs = {
    c: read_dataset(f, required=p.dofs)
    for c, f in zip(p.controllers, snakemake.input.runs, strict=True)
}
resp = response_dataset(runs, read_dataset(snakemake.input.test), **p.options)
resp["weighted_ratio"] = weighted_ratio(resp)
prov = inherit_engine(p.provenance, *(r.attrs for r in runs.values()))
write_dataset(resp, o.responses, provenance=prov)
table = weighted_tables(read_dataset(o.responses))
write_table(table, o.csv, md_path=o.md, float_format="%.3f", provenance=prov)
