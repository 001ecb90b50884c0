"""Workflow entry of the schedule stage: the K/C schedules of one test and their case files.

:func:`write_schedules` writes, for every controller of one test,
``results/schedules/{controller}_{test}.nc`` (:func:`fowtwin.schedule.controller_schedule`)
and the engine case file ``results/cases/{controller}_{test}.nc`` that the runs stage
simulates (:func:`fowtwin.schedule.run_case`), in one job: the lookup table, the calibration
and the test train are read once.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from fowtwin.engines import case_to_dataset
from fowtwin.io import read_dataset, write_dataset
from fowtwin.schedule import controller_schedule, read_calibration, run_case
from fowtwin.tmd import ideal_calibration
from fowtwin.workflow.config_values import inherit_engine

__all__ = ["write_schedules"]


def write_schedules(
    *,
    test: str,
    controllers: Sequence[str],
    train,
    lookup,
    detections: Mapping,
    calibration,
    schedules: Sequence,
    cases: Sequence,
    mass: float,
    passive_sea_state: str,
    run: Mapping,
    provenance=None,
):
    """The schedule and the case file of every controller on one test.

    Parameters
    ----------
    test : str
        Test name (``{test}``); the cases are named ``{controller}_{test}``.
    controllers : sequence of str
        Controllers, in the order of ``schedules`` and ``cases``.
    train, lookup : path-like
        ``results/waves/test_{test}.nc`` and ``results/lookup/lookup.nc``.
    detections : Mapping
        Detector controller -> its ``results/detection/{controller}_{test}.nc``.
    calibration : path-like or None
        Table 5's calibration file (``f0 = a k^b``), or None for the ideal eq-9 one.
    schedules, cases : sequence of path-like
        Files to write, one per controller.
    mass : float
        Mass of one TMD. [kg]
    passive_sea_state : str
        The design sea state of the ``passive`` controller.
    run : Mapping
        ``runs`` settings of the case files (``fidelity``, ``dt``).
    provenance : Mapping, optional
        Attributes of the written files (the lookup's engine is added).

    Returns
    -------
    list of str
        The case names written.
    """
    cal = read_calibration(calibration) if calibration else ideal_calibration(mass)
    lookup_ds = read_dataset(lookup)
    train_ds = read_dataset(train)
    prov = inherit_engine(provenance, lookup_ds.attrs)
    names = []
    for controller, sched_path, case_path in zip(
        controllers, schedules, cases, strict=True
    ):
        detection = (
            read_dataset(detections[controller], required=["Te_detected"])
            if controller in detections
            else None
        )
        sched = controller_schedule(
            controller,
            lookup_ds,
            calibration=cal,
            mass=mass,
            detection=detection,
            passive_sea_state=passive_sea_state,
        )
        write_dataset(sched, sched_path, provenance=prov)
        name = f"{controller}_{test}"
        # the case from the schedule as written (what a rerun of the runs stage would read)
        case = run_case(train_ds, read_dataset(sched_path), name=name, **run)
        write_dataset(case_to_dataset(case), case_path, provenance=prov)
        names.append(name)
    return names
