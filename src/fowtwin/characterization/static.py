"""Static equilibrium (Table 6 analogue) and the quasi-static mooring offset test (fig 12),
run on the surrogate's model. Part of :mod:`fowtwin.characterization`.
"""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd
import xarray as xr

from fowtwin.deck import read_deck
from fowtwin.model.mooring import fairlead_tensions, mooring_system
from fowtwin.model.mooring import static_equilibrium as _static_equilibrium

logger = logging.getLogger(__name__)


# --------------------------------------------------------------------------------------
# static position and mooring offset test
# --------------------------------------------------------------------------------------
def static_table(model):
    """Static equilibrium of the model as a Table 6 analogue.

    Parameters
    ----------
    model : xarray.Dataset
        The model dataset (``results/model/surrogate.nc``).

    Returns
    -------
    pandas.DataFrame
        Columns ``DOF`` (X, Y, Z, RX, RY, RZ), ``value``, ``unit``, ``modelled``. Y, RX, RZ are
        not degrees of freedom of the surrogate (head seas, symmetric platform) and are 0.
    """
    q0 = model["equilibrium"].values
    rows = [
        ("X", q0[0], "m", True),
        ("Y", 0.0, "m", False),
        ("Z", q0[1], "m", True),
        ("RX", 0.0, "deg", False),
        ("RY", np.rad2deg(q0[2]), "deg", True),
        ("RZ", 0.0, "deg", False),
    ]
    return pd.DataFrame(rows, columns=["DOF", "value", "unit", "modelled"])


def mooring_offset_test(model, offsets, *, deck_dir=None):
    """Quasi-static surge offset test: fairlead tensions and restoring force (fig 12).

    At each imposed surge offset, heave and pitch are balanced under weight, buoyancy,
    hydrostatics and the nonlinear MoorPy mooring of the deck.

    Parameters
    ----------
    model : xarray.Dataset
        The model dataset.
    offsets : array-like
        Surge offsets from the PRP's rest position [m].
    deck_dir : path-like, optional
        Deck folder (None = rosco's deck); must be the one the model was built from.

    Returns
    -------
    xarray.Dataset
        ``fairlead_tension`` (offset, line) [N], ``surge_force`` (offset) [N] (mooring
        restoring force, positive along +x), ``PtfmHeave`` [m], ``PtfmPitch`` [deg].
    """
    deck = read_deck(deck_dir)
    ms = mooring_system(deck["moordyn_file"], float(model["water_depth"]))
    offsets = np.asarray(offsets, dtype=float)
    x0 = float(model["equilibrium"][0])
    kw = {
        "c_hst": model["hydrostatic_stiffness"].values
        + model["additional_stiffness"].values,
        "buoyancy": float(model["buoyancy"]),
        "weight": float(model["weight"]),
        "first_moment_x": float(model["first_moment_x"]),
        "first_moment_z": float(model["first_moment_z"]),
        "g": float(model["gravity"]),
    }
    tension, force, heave, pitch = [], [], [], []
    for dx in offsets:
        q = _static_equilibrium(ms, fixed_surge=x0 + dx, **kw)
        tension.append(fairlead_tensions(ms, q))
        body = ms.bodyList[0]
        force.append(float(body.getForces(lines_only=True)[0]))
        heave.append(q[1])
        pitch.append(np.rad2deg(q[2]))
    logger.info("mooring offset test: %d offsets", offsets.size)
    return xr.Dataset(
        {
            "fairlead_tension": (("offset", "line"), np.array(tension)),
            "surge_force": ("offset", np.array(force)),
            "PtfmHeave": ("offset", np.array(heave)),
            "PtfmPitch": ("offset", np.array(pitch)),
        },
        coords={"offset": offsets, "line": np.arange(1, len(tension[0]) + 1)},
    )
