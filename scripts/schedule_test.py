"""Snakemake script: the K/C schedules of every controller on one test (fig 9, eqs 8-10) and
the engine case files of those runs."""

from fowtwin.logs import script_logger
from fowtwin.workflow.schedule import write_schedules

script_logger(snakemake.log[0])
i, p = snakemake.input, snakemake.params
write_schedules(
    test=snakemake.wildcards.test,
    controllers=p.controllers,
    train=i.test,
    lookup=i.lookup,
    detections=dict(zip(p.detectors, i.detections, strict=True)),
    calibration=i.calibration[0] if i.calibration else None,
    schedules=snakemake.output.schedules,
    cases=snakemake.output.cases,
    mass=p.mass,
    passive_sea_state=p.passive_sea_state,
    run=p.run,
    provenance=p.provenance,
)
