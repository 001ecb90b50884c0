"""Snakemake script: the K/C schedule of one controller on one test (fig 9, eqs 8-10) and
the engine case file of that run."""

from fowtwin.engines import case_to_dataset
from fowtwin.io import read_dataset, write_dataset
from fowtwin.logs import script_logger
from fowtwin.schedule import controller_schedule, read_calibration, run_case
from fowtwin.tmd import ideal_calibration
from fowtwin.workflow import inherit_engine

script_logger(snakemake.log[0])
i, p, w = snakemake.input, snakemake.params, snakemake.wildcards
cal = read_calibration(i.calibration[0]) if i.calibration else ideal_calibration(p.mass)
detection = (
    read_dataset(i.detection[0], required=["Te_detected"]) if i.detection else None
)
lookup = read_dataset(i.lookup)
sched = controller_schedule(
    p.controller,
    lookup,
    calibration=cal,
    mass=p.mass,
    detection=detection,
    passive_sea_state=p.passive_sea_state,
)
prov = inherit_engine(p.provenance, lookup.attrs)
write_dataset(sched, snakemake.output.schedule, provenance=prov)
case = run_case(
    read_dataset(i.test),
    read_dataset(snakemake.output.schedule),
    name=f"{w.controller}_{w.test}",
    **p.run,
)
write_dataset(case_to_dataset(case), snakemake.output.case, provenance=prov)
