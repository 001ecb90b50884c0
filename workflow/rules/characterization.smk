# Characterization stage (paper: "Characterization tests", "TMD set-point characterization"):
# static position (Table 6), mooring offset test (fig 12), free decays (fig 13) and the TMD
# system identification with its calibration f0 = a k^b (eq. 10, Table 5), on the surrogate.


localrules:
    characterization,


# The static position (Table 6), the mooring offset test (fig 12 data) and the free decays
# (fig 13 data) with figs 12 and 13, in one job: short computations on the model.
rule characterization_tests:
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
        offset="results/characterization/offset.nc",
        decay="results/characterization/free_decay.nc",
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
        "logs/characterization/characterization_tests.log",
    params:
        offset=config["characterization"]["offset"],
        free_decay=config["characterization"]["free_decay"],
        deck_dir=config["engine"]["deck_dir"],
        static_provenance=prov(engine="surrogate"),
        offset_provenance=prov(
            "characterization.offset", "engine.deck_dir", engine="surrogate"
        ),
        decay_provenance=prov("characterization.free_decay", engine="surrogate"),
    script:
        "../../scripts/characterization_tests.py"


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
    priority: 5
    params:
        sid=config["characterization"]["tmd_sid"],
        provenance=prov("characterization.tmd_sid", engine="surrogate"),
    script:
        "../../scripts/characterization_tmd_sid.py"


rule characterization:
    input:
        "results/model/surrogate.nc",
        rules.characterization_tests.output,
        rules.characterization_tmd_sid.output,
