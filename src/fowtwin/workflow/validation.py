"""The validation stage's case list, OpenFAST settings and committed references (issue #12)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

__all__ = [
    "COMMITTED_DIR",
    "VALIDATION_WORK_DIR",
    "committed_reference",
    "run_validation_compare",
    "validation_case_names",
    "validation_openfast_settings",
]

#: Folder of the validation's OpenFAST case folders (finished ones are reused).
VALIDATION_WORK_DIR = "results/validation/openfast/cases"

#: Repository folder of the committed compact references.
COMMITTED_DIR = Path("tests") / "data" / "validation"


def validation_case_names(config: Mapping):
    """Names of the validation cases of the config (:func:`fowtwin.validation.case_names`)."""
    from fowtwin.validation import case_names

    return case_names(config["validation"])


def validation_openfast_settings(config: Mapping):
    """``get_engine("openfast", **settings)`` of the validation's reference runs. (dict)"""
    from fowtwin.workflow.engines import engine_settings

    return {**engine_settings(config, "openfast"), "work_dir": VALIDATION_WORK_DIR}


def committed_reference(basedir, vcase):
    """Path of the committed compact reference of ``vcase`` in the repository. (str)"""
    return str(Path(basedir) / COMMITTED_DIR / f"{vcase}.nc")


def run_validation_compare(references, runs, output, *, validation, provenance):
    """Write the validation table(s) and figures from the references and surrogate runs.

    Parameters
    ----------
    references, runs : Mapping
        Case name -> path of the compact OpenFAST reference / the surrogate run.
    output : snakemake output
        ``table``, ``md``, ``psd``, ``fig07`` paths; the damping-sensitivity and scheduled-
        gains tables are written next to ``table`` (``validation_damping_sensitivity`` and
        ``validation_scheduled_gains``, .csv and .md).
    validation : Mapping
        The ``validation`` config section.
    provenance : Mapping
        Provenance attributes.
    """
    from fowtwin.io import read_dataset, write_table
    from fowtwin.plots._common import save_figure
    from fowtwin.plots.validation import fig07_simplified_vs_full, validation_psd
    from fowtwin.validation.compare import (
        damping_sensitivity,
        recovered_gains,
        validation_table,
    )

    refs = {k: read_dataset(v) for k, v in references.items()}
    surs = {k: read_dataset(v) for k, v in runs.items()}
    engines = {
        "engine": "surrogate vs openfast",
        "engine_version": (
            f"{next(iter(surs.values())).attrs.get('engine_version', '')} vs "
            f"{next(iter(refs.values())).attrs.get('engine_version', '')}"
        ),
    }
    prov = {**dict(provenance), **engines}
    bands = {
        "lead_in_s": float(validation["lead_in_s"]),
        "lf_cutoff_hz": float(validation["lf_cutoff_hz"]),
        "wave_band_hz": tuple(validation["wave_band_hz"]),
    }
    pairs = {k: (refs[k], surs[k]) for k in refs}
    table = validation_table(pairs, **bands)
    write_table(table, output.table, md_path=output.md, provenance=prov)
    folder = Path(output.table).parent
    sens = damping_sensitivity(table)
    write_table(
        sens,
        folder / "validation_damping_sensitivity.csv",
        md_path=folder / "validation_damping_sensitivity.md",
        provenance=prov,
    )
    if "scheduled" in refs:
        gains = recovered_gains(refs["scheduled"])
        write_table(
            gains,
            folder / "validation_scheduled_gains.csv",
            md_path=folder / "validation_scheduled_gains.md",
            provenance=prov,
        )
    save_figure(
        validation_psd(
            pairs,
            list(validation["sea_states"]),
            lead_in_s=bands["lead_in_s"],
            lf_cutoff_hz=bands["lf_cutoff_hz"],
        ),
        output.psd,
    )
    full = refs.get(f"{validation['simplified']}_light")
    save_figure(
        fig07_simplified_vs_full(
            full, refs["simplified"], lead_in_s=bands["lead_in_s"]
        ),
        output.fig07,
    )
