"""fowtwin: a reproducible digital-twin workflow for a floating offshore wind turbine.

The package holds all physics, statistics, optimisation and I/O of the study; the Snakemake
workflow around it (``Snakefile``, ``workflow/rules``, ``scripts``) only wires files together.
"""

#: The package version (the single source: ``pyproject.toml`` reads it from here). A literal
#: rather than ``importlib.metadata.version``, which costs about 70 ms in every job process.
__version__ = "0.1.0"

__all__ = ["__version__"]
