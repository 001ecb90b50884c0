"""Snakemake script: the K/C schedule of one controller on one test (fig 9, eqs 8-10)."""

from fowtwin.io import read_dataset, write_dataset
from fowtwin.logs import script_logger
from fowtwin.schedule import controller_schedule, read_calibration
from fowtwin.tmd import ideal_calibration

script_logger(snakemake.log[0])
i, p = snakemake.input, snakemake.params
cal = read_calibration(i.calibration[0]) if i.calibration else ideal_calibration(p.mass)
detection = (
    read_dataset(i.detection[0], required=["Te_detected"]) if i.detection else None
)
sched = controller_schedule(
    p.controller,
    read_dataset(i.lookup),
    calibration=cal,
    mass=p.mass,
    detection=detection,
    fixed_sea_state=p.fixed_sea_state,
)
write_dataset(sched, snakemake.output.schedule, provenance=p.provenance)
