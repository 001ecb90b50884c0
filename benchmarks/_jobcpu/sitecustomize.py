"""Per-process CPU record for ``bench_study.py --per-rule`` (on PYTHONPATH of the study only).

Every Python process of the study (Snakemake itself and each job's script) appends one JSON
line to ``$FOWTWIN_BENCH_JOBS`` when it exits: its own CPU time (user + system, children
excluded), the script file and, for a Snakemake job, its rule name.
"""

import atexit
import json
import os
import resource
import sys

_OUT = os.environ.get("FOWTWIN_BENCH_JOBS")


def _record():
    usage = resource.getrusage(resource.RUSAGE_SELF)
    job = getattr(sys.modules.get("__main__"), "snakemake", None)
    line = {
        "script": os.path.basename(sys.argv[0]) if sys.argv else "",
        "rule": getattr(job, "rule", None),
        "cpu": usage.ru_utime + usage.ru_stime,
    }
    with open(_OUT, "a", encoding="utf-8") as f:
        f.write(json.dumps(line) + "\n")


if _OUT:
    atexit.register(_record)
