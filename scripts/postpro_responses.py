"""Snakemake script: RAOs, bin areas and controller ratios per block of one test."""

from fowtwin.io import read_dataset, write_dataset
from fowtwin.logs import script_logger
from fowtwin.postpro import response_dataset

script_logger(snakemake.log[0])
p = snakemake.params
runs = {
    c: read_dataset(f, required=p.dofs)
    for c, f in zip(p.controllers, snakemake.input.runs, strict=True)
}
resp = response_dataset(runs, read_dataset(snakemake.input.test), **p.options)
write_dataset(resp, snakemake.output.responses, provenance=p.provenance)
