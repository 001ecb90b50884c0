"""fowtwin: a reproducible digital-twin workflow for a floating offshore wind turbine.

The package holds all physics, statistics, optimisation and I/O of the study; the Snakemake
workflow around it (``Snakefile``, ``workflow/rules``, ``scripts``) only wires files together.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("fowtwin")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"

__all__ = ["__version__"]
