"""The validation stage's case list, OpenFAST settings and committed references (issue #12)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

__all__ = [
    "COMMITTED_DIR",
    "VALIDATION_WORK_DIR",
    "committed_reference",
    "run_cpu_seconds",
    "run_validation_compare",
    "validation_case_names",
    "validation_openfast_settings",
    "validation_references",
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
    """``get_engine("openfast", **settings)`` of the validation's reference runs. (dict)

    The TMD end stops are inactive (stop spring and damper 0): the validation compares the
    linear dynamics the surrogate models (it has no stops), and the committed references
    were made so.
    """
    from fowtwin.workflow.engines import engine_settings

    return {
        **engine_settings(config, "openfast"),
        "work_dir": VALIDATION_WORK_DIR,
        "stop_stiffness": 0.0,
        "stop_damping": 0.0,
    }


def committed_reference(basedir, vcase):
    """Path of the committed compact reference of ``vcase`` in the repository. (str)"""
    return str(Path(basedir) / COMMITTED_DIR / f"{vcase}.nc")


def run_cpu_seconds(case_id):
    """CPU time of a finished validation OpenFAST run, from its case folder's stamp [s]
    (NaN if the stamp has none)."""
    import json

    stamp = Path(VALIDATION_WORK_DIR) / case_id / "fowtwin_done.json"
    return float(json.loads(stamp.read_text(encoding="utf-8")).get("cpu_s", "nan"))


def validation_references(config: Mapping, basedir):
    """Paths of the compact references the comparison reads, in case order: made by the
    workflow (``validation.reference: openfast``) or committed. (list of str)"""
    names = validation_case_names(config)
    if config["validation"]["reference"] == "none":
        return []
    if config["validation"]["reference"] == "openfast":
        return [f"results/validation/reference/{c}.nc" for c in names]
    return [committed_reference(basedir, c) for c in names]


def run_validation_compare(references, model, output, *, config, provenance):
    """Check the references, run the surrogate on each, write the tables and figures.

    Parameters
    ----------
    references : Mapping
        Case name -> path of its compact OpenFAST reference (committed or made here).
    model : path-like
        ``results/model/surrogate.nc``.
    output : snakemake output
        ``runs`` (one surrogate run per case, in order), ``table``, ``md``,
        ``sensitivity``, ``gains``, ``decay`` (CSV; .md next to each), ``psd``, ``fig07``.
    config : Mapping
        ``validation``, ``sea_states``, ``synthesis`` (wave-synthesis settings) and
        ``tmd_mass`` [kg].
    provenance : Mapping
        Provenance attributes.

    Raises
    ------
    ValueError
        If a reference was made for another case than the config defines.
    """
    from fowtwin.engines import get_engine
    from fowtwin.io import read_dataset, write_dataset, write_table
    from fowtwin.plots._common import save_figure
    from fowtwin.plots.validation import fig07_simplified_vs_full, validation_psd
    from fowtwin.validation import reference_for_case, validation_case
    from fowtwin.validation.compare import (
        damping_sensitivity,
        decay_periods,
        recovered_gains,
        surrogate_run,
        validation_table,
    )

    validation = config["validation"]
    engine = get_engine("surrogate", model=model, tmd_mass=config["tmd_mass"])
    model = engine.model  # loaded once, its TMD mass checked against tmd.mass
    refs, surs = {}, {}
    for (name, path), run_path in zip(references.items(), output.runs, strict=True):
        case = validation_case(
            name,
            validation,
            config["sea_states"],
            config["synthesis"],
            tmd_mass=config["tmd_mass"],
        )
        refs[name] = reference_for_case(read_dataset(path), case, source=str(path))
        surs[name] = surrogate_run(refs[name], model)
        surs[name].attrs.update(case_name=name, case_id=case.case_id)
        write_dataset(surs[name], run_path, provenance=provenance)
    prov = {
        **dict(provenance),
        "engine": "surrogate vs openfast",
        "engine_version": (
            f"{engine.version} vs {next(iter(refs.values())).attrs.get('engine_version')}"
        ),
    }
    bands = {
        "lead_in_s": float(validation["lead_in_s"]),
        "lf_cutoff_hz": float(validation["lf_cutoff_hz"]),
        "wave_band_hz": tuple(validation["wave_band_hz"]),
    }
    pairs = {k: (refs[k], surs[k]) for k in refs}
    table = validation_table(pairs, **bands)
    write_table(table, output.table, md_path=output.md, provenance=prov)
    for df, path in (
        (damping_sensitivity(table), output.sensitivity),
        (recovered_gains(refs["scheduled"]), output.gains),
        (decay_periods(*pairs["decay"]), output.decay),
    ):
        write_table(df, path, md_path=Path(path).with_suffix(".md"), provenance=prov)
    save_figure(
        validation_psd(
            pairs,
            list(validation["sea_states"]),
            lead_in_s=bands["lead_in_s"],
            lf_cutoff_hz=bands["lf_cutoff_hz"],
        ),
        output.psd,
    )
    full = refs[f"{validation['simplified']}_light"]
    save_figure(
        fig07_simplified_vs_full(
            full, refs["simplified"], lead_in_s=bands["lead_in_s"]
        ),
        output.fig07,
    )
