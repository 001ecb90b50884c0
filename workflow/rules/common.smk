# Workflow plumbing only: wildcard constraints, provenance and target helpers.
# Physics and file parsing live in the fowtwin package.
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
