# Validation stage (issue #12): the surrogate against OpenFAST on the project's own decks.
# Reference cases come from the `validation` config (fowtwin.validation.cases). With
# validation.reference: openfast their runs are made here on the user's executable and
# compacted to results/validation/reference/; with `committed` (the default) the compact
# copies under tests/data/validation are used and nothing needs OpenFAST. The comparison job
# checks that every reference is the configured case, drives the surrogate with each
# reference's own elevation and K/C, and writes the table and the figures.

VALIDATION_CASES = fw.validation_case_names(config)
VALIDATION_KEYS = ["validation", "sea_states", "tmd.mass", *SYNTHESIS_KEYS]
# the compact references: made here (reference: openfast) or the committed copies
VALIDATION_REFERENCES = fw.validation_references(config, workflow.basedir)


localrules:
    validation,


if config["validation"]["reference"] == "openfast":

    rule validation_case:
        output:
            case="results/validation/cases/{vcase}.nc",
        log:
            "logs/validation/validation_case/{vcase}.log",
        wildcard_constraints:
            vcase="|".join(VALIDATION_CASES),
        params:
            validation=config["validation"],
            sea_states=config["sea_states"],
            synthesis=SYNTHESIS,
            tmd_mass=config["tmd"]["mass"],
            provenance=prov(*VALIDATION_KEYS),
        script:
            "../../scripts/validation_case.py"

    rule validation_openfast:
        input:
            case="results/validation/cases/{vcase}.nc",
        output:
            run="results/validation/openfast/{vcase}.nc",
        log:
            "logs/validation/validation_openfast/{vcase}.log",
        threads: 1
        resources:
            runtime=int(config["engine"]["openfast"]["timeout_s"] // 60) + 10,
            mem_mb=4000,
        params:
            engine="openfast",
            settings=fw.validation_openfast_settings(config),
            provenance=prov(
                "engine.openfast", "engine.deck_dir", "tmd.mass", "tmd.stc_files"
            ),
        script:
            "../../scripts/simulate_case.py"

    rule validation_reference:
        input:
            case="results/validation/cases/{vcase}.nc",
            run="results/validation/openfast/{vcase}.nc",
        output:
            reference="results/validation/reference/{vcase}.nc",
        log:
            "logs/validation/validation_reference/{vcase}.log",
        params:
            lead_in_s=config["validation"]["lead_in_s"],
            provenance=prov(*VALIDATION_KEYS),
        script:
            "../../scripts/validation_reference.py"


rule validation_compare:
    input:
        references=VALIDATION_REFERENCES,
        model="results/model/surrogate.nc",
    output:
        runs=expand("results/validation/surrogate/{vcase}.nc", vcase=VALIDATION_CASES),
        table=report(
            "results/tables/validation_surrogate_openfast.csv",
            caption="../report/validation_table.rst",
            category="Validation",
        ),
        md="results/tables/validation_surrogate_openfast.md",
        sensitivity="results/tables/validation_damping_sensitivity.csv",
        gains="results/tables/validation_scheduled_gains.csv",
        decay="results/tables/validation_decay_periods.csv",
        psd=report(
            "results/figures/validation_psd.png",
            caption="../report/validation_psd.rst",
            category="Validation",
        ),
        fig07=report(
            "results/figures/fig07_simplified_vs_full.png",
            caption="../report/fig07.rst",
            category="Validation",
        ),
    log:
        "logs/validation/validation_compare.log",
    params:
        cases=VALIDATION_CASES,
        validation=config["validation"],
        sea_states=config["sea_states"],
        synthesis=SYNTHESIS,
        tmd_mass=config["tmd"]["mass"],
        provenance=prov(*VALIDATION_KEYS),
    script:
        "../../scripts/validation_compare.py"


rule validation:
    input:
        rules.validation_compare.output
        if config["validation"]["reference"] != "none"
        else [],
