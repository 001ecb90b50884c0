# Engine stage (DESIGN section 3): the built-in surrogate's model, built from the base deck.


localrules:
    engine,


# First in line (priority): the lookup, characterization, validation and run stages wait on it.
rule build_surrogate:
    output:
        model="results/model/surrogate.nc",
    log:
        "logs/engine/build_surrogate.log",
    priority: 10
    params:
        deck_dir=config["engine"]["deck_dir"],
        tmd_mass=config["tmd"]["mass"],
        stc_files=config["tmd"]["stc_files"],
        surrogate=config["engine"]["surrogate"],
        provenance=prov(
            "engine.deck_dir", "tmd.mass", "tmd.stc_files", "engine.surrogate"
        ),
    script:
        "../../scripts/build_surrogate.py"


rule engine:
    input:
        rules.build_surrogate.output,
