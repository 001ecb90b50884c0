"""Logging set-up for Snakemake scripts and the command line (never called by the library)."""

import logging
import sys
from pathlib import Path


def script_logger(log_path, *, name="fowtwin", level=logging.INFO):
    """Send fowtwin's log records and the process's stderr to one log file.

    Parameters
    ----------
    log_path : str or path-like
        The rule's ``log:`` file; its folder is created.
    name : str
        Logger whose records are captured (``"fowtwin"`` catches every package module).
    level : int
        Logging level.

    Returns
    -------
    logging.Logger
        The configured logger.
    """
    path = Path(log_path)
    path.parent.mkdir(parents=True, exist_ok=True)
    stream = open(path, "a", buffering=1, encoding="utf-8")  # noqa: SIM115 (lives as long as the job)
    sys.stderr = stream
    handler = logging.StreamHandler(stream)
    handler.setFormatter(
        logging.Formatter("%(asctime)s %(levelname)s %(name)s: %(message)s")
    )
    root = logging.getLogger()
    root.handlers[:] = [handler]
    root.setLevel(level)
    logger = logging.getLogger(name)
    logger.setLevel(level)
    logging.captureWarnings(True)
    return logger
