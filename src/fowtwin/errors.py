"""Exceptions raised by fowtwin, each naming what failed and where to look."""


class FowtwinError(Exception):
    """Base class of every error fowtwin raises on purpose."""


class ConfigError(FowtwinError, ValueError):
    """A configuration value is missing, malformed or inconsistent with another."""


class DatasetError(FowtwinError, ValueError):
    """A netCDF file cannot be read, or lacks a variable, dimension or unit it must have."""


class DeckError(FowtwinError, ValueError):
    """An OpenFAST deck (folder or file) is missing, unreadable or inconsistent."""


class EngineError(FowtwinError, RuntimeError):
    """A simulation engine failed, hung or produced output that cannot be trusted.

    Parameters
    ----------
    message : str
        What went wrong.
    case_id : str, optional
        The case that failed.
    log_path : str, optional
        The engine's own log for that case.
    """

    def __init__(self, message, *, case_id=None, log_path=None):
        parts = [message]
        if case_id is not None:
            parts.append(f"case {case_id}")
        if log_path is not None:
            parts.append(f"log: {log_path}")
        super().__init__(" | ".join(parts))
        self.case_id = case_id
        self.log_path = log_path
