# fowtwin: digital-twin workflow for the IEA-15-240-RWT on VolturnUS-S with re-tuned hull TMDs.
# Table of contents only: config validation, the stage rule files in DAG order, rule all.
from pathlib import Path

from snakemake.utils import min_version

from fowtwin.config import validate_config

min_version("9.0")


configfile: Path(workflow.basedir) / "config" / "config.yaml"


validate_config(config, schema_path=Path(workflow.basedir) / "config" / "schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/waves.smk"
include: "workflow/rules/engine.smk"
include: "workflow/rules/characterization.smk"
include: "workflow/rules/forecast.smk"
include: "workflow/rules/ga.smk"
include: "workflow/rules/detection.smk"
include: "workflow/rules/lookup.smk"
include: "workflow/rules/schedule.smk"
include: "workflow/rules/runs.smk"
include: "workflow/rules/postpro.smk"
include: "workflow/rules/validation.smk"
include: "workflow/rules/sweeps.smk"
include: "workflow/rules/report.smk"


localrules:
    all,


rule all:
    default_target: True
    input:
        rules.waves.input,
        rules.engine.input,
        rules.characterization.input,
        rules.forecast.input,
        rules.detection.input,
        rules.lookup.input,
        rules.schedule.input,
        rules.runs.input,
        rules.postpro.input,
        rules.validation.input,
        rules.sweeps.input,
