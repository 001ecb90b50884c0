# Characterization stage (paper: "Characterization tests", "TMD set-point characterization"):
# static position (Table 6), mooring offset test (fig 12), free decays (fig 13) and the TMD
# system identification with its calibration f0 = a k^b (eq. 10, Table 5), on the surrogate.


localrules:
    characterization_static,
    characterization_figures,
    characterization,


rule characterization_static:
    input:
        model="results/model/surrogate.nc",
    output:
        csv=report(
            "results/tables/table6_static.csv",
            caption="../report/table6.rst",
            category="Characterization",
        ),
        md="results/tables/table6_static.md",
        provenance="results/tables/table6_static.provenance.yaml",
    log:
        "logs/characterization/characterization_static.log",
    params:
        provenance=prov(engine="surrogate"),
    script:
        "../../scripts/characterization_static.py"


rule characterization_offset:
    input:
        model="results/model/surrogate.nc",
    output:
        offset="results/characterization/offset.nc",
    log:
        "logs/characterization/characterization_offset.log",
    params:
        offset=config["characterization"]["offset"],
        deck_dir=config["engine"]["deck_dir"],
        provenance=prov(
            "characterization.offset", "engine.deck_dir", engine="surrogate"
        ),
    script:
        "../../scripts/characterization_offset.py"


rule characterization_free_decay:
    input:
        model="results/model/surrogate.nc",
    output:
        decay="results/characterization/free_decay.nc",
    log:
        "logs/characterization/characterization_free_decay.log",
    params:
        free_decay=config["characterization"]["free_decay"],
        provenance=prov("characterization.free_decay", engine="surrogate"),
    script:
        "../../scripts/characterization_free_decay.py"


rule characterization_tmd_sid:
    input:
        model="results/model/surrogate.nc",
    output:
        sid="results/characterization/tmd_sid.nc",
        csv=report(
            "results/tables/table5_tmd_calibration.csv",
            caption="../report/table5.rst",
            category="Characterization",
        ),
        md="results/tables/table5_tmd_calibration.md",
        provenance="results/tables/table5_tmd_calibration.provenance.yaml",
    log:
        "logs/characterization/characterization_tmd_sid.log",
    params:
        sid=config["characterization"]["tmd_sid"],
        provenance=prov("characterization.tmd_sid", engine="surrogate"),
    script:
        "../../scripts/characterization_tmd_sid.py"


rule characterization_figures:
    input:
        offset="results/characterization/offset.nc",
        decay="results/characterization/free_decay.nc",
    output:
        fig12=report(
            "results/figures/fig12_mooring_offset.png",
            caption="../report/fig12.rst",
            category="Characterization",
        ),
        fig13=report(
            "results/figures/fig13_free_decay.png",
            caption="../report/fig13.rst",
            category="Characterization",
        ),
    log:
        "logs/characterization/characterization_figures.log",
    script:
        "../../scripts/characterization_figures.py"


rule characterization:
    input:
        "results/model/surrogate.nc",
        rules.characterization_static.output,
        rules.characterization_offset.output,
        rules.characterization_free_decay.output,
        rules.characterization_tmd_sid.output,
        rules.characterization_figures.output,
