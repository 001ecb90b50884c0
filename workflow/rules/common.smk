# Workflow plumbing only: wildcard constraints, provenance and target helpers.
# Physics and file parsing live in the fowtwin package.
from fowtwin.engines import resolve_engine
from fowtwin.io import provenance as _provenance


wildcard_constraints:
    sea_state="|".join(config["sea_states"]),
    test="|".join(config["tests"]),
    seed=r"\d+",
    duration="|".join(config["waves"]["durations"]),


def prov(*sections):
    """Provenance attrs for outputs that depend on the named config sections."""
    return _provenance("+".join(sections), {s: config.get(s) for s in sections})


SYNTHESIS_KEYS = (
    "dt",
    "n_components",
    "alpha",
    "cutoff",
    "cutoff_fraction",
    "apply_c_cal",
)


def synthesis():
    """Wave-synthesis settings shared by every train."""
    return {k: config["waves"][k] for k in SYNTHESIS_KEYS}


def reference_trains():
    """(sea_state, seed) -> path of the reference (3h) train, in config order."""
    return {
        (ss, seed): f"results/waves/trains/{ss}_seed{seed}_3h.nc"
        for ss in config["sea_states"]
        for seed in config["waves"]["seeds"]
    }


# The engine every simulation runs on (engine: auto resolved once, with a logged warning when
# it falls back to the surrogate) and the keyword options its simulate() takes.
RUN_ENGINE = resolve_engine(
    config["engine"]["name"], config["engine"]["openfast"]["executable"]
)
RUN_OPTIONS = {
    # engine.surrogate holds model-building settings (engine stage); the model file itself
    # is a rule input, passed to get_engine as model=
    "surrogate": {"tmd_mass": config["tmd"]["mass"]},
    "openfast": {
        **{k: v for k, v in config["engine"]["openfast"].items() if k != "retries"},
        "work_dir": "results/runs/openfast",
        "deck_dir": config["engine"]["deck_dir"],
        "tmd_mass": config["tmd"]["mass"],
        "stc_files": config["tmd"].get("stc_files"),
    },
}[RUN_ENGINE]
