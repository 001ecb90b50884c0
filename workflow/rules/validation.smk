# Validation stage (issue #12): the surrogate against OpenFAST on the project's own decks.
# Reference cases come from the `validation` config (fowtwin.validation.cases); their OpenFAST
# runs are made here on the user's executable (validation.reference: openfast) or taken from
# the compact copies committed under tests/data/validation (committed: nothing needs
# OpenFAST, each copy is checked to be the configured case).

VALIDATION_CASES = fw.validation_case_names(config)
VALIDATION_KEYS = ["validation", "sea_states", "tmd.mass", *SYNTHESIS_KEYS]


localrules:
    validation,
    validation_compare,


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


if config["validation"]["reference"] == "openfast":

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
            provenance=prov(*VALIDATION_KEYS),
        script:
            "../../scripts/validation_reference.py"

else:

    rule validation_reference:
        input:
            case="results/validation/cases/{vcase}.nc",
            committed=fw.committed_reference(workflow.basedir, "{vcase}"),
        output:
            reference="results/validation/reference/{vcase}.nc",
        log:
            "logs/validation/validation_reference/{vcase}.log",
        params:
            provenance=prov(*VALIDATION_KEYS),
        script:
            "../../scripts/validation_reference.py"


rule validation_surrogate:
    input:
        reference="results/validation/reference/{vcase}.nc",
        model="results/model/surrogate.nc",
    output:
        run="results/validation/surrogate/{vcase}.nc",
    log:
        "logs/validation/validation_surrogate/{vcase}.log",
    params:
        tmd_mass=config["tmd"]["mass"],
        provenance=prov(*VALIDATION_KEYS),
    script:
        "../../scripts/validation_surrogate.py"


rule validation_compare:
    input:
        references=expand(
            "results/validation/reference/{vcase}.nc", vcase=VALIDATION_CASES
        ),
        runs=expand("results/validation/surrogate/{vcase}.nc", vcase=VALIDATION_CASES),
    output:
        table="results/tables/validation_surrogate_openfast.csv",
        md="results/tables/validation_surrogate_openfast.md",
        psd="results/figures/validation_psd.png",
        fig07="results/figures/fig07_simplified_vs_full.png",
    log:
        "logs/validation/validation_compare.log",
    params:
        cases=VALIDATION_CASES,
        validation=config["validation"],
        provenance=prov(*VALIDATION_KEYS),
    script:
        "../../scripts/validation_compare.py"


rule validation:
    input:
        rules.validation_compare.output,
