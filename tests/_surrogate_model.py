"""One surrogate model per test session (building it reads the deck: ~10 s)."""

from functools import cache


@cache
def built_model():
    """The model dataset of the default deck (:func:`fowtwin.model.build_model`)."""
    from fowtwin.model import build_model

    return build_model()
