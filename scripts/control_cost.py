"""Snakemake script: the cost of control of every controller and test (control_cost.csv)."""

from fowtwin.control_cost import control_cost_table
from fowtwin.io import read_dataset, write_table
from fowtwin.logs import script_logger
from fowtwin.workflow import inherit_engine

script_logger(snakemake.log[0])
i, p, o = snakemake.input, snakemake.params, snakemake.output
keys = [tuple(k) for k in p.cases]
runs = {k: read_dataset(f) for k, f in zip(keys, i.runs, strict=True)}
schedules = {k: read_dataset(f) for k, f in zip(keys, i.schedules, strict=True)}
table = control_cost_table(runs, schedules, limit=p.stroke_limit, skip_s=p.skip_s)
prov = inherit_engine(p.provenance, *(r.attrs for r in runs.values()))
write_table(table, o.csv, md_path=o.md, float_format="%.4g", provenance=prov)
