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
