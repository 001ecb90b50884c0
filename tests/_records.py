"""Elevation records shared by the engine tests."""

import numpy as np
import xarray as xr


def burst_elevation(duration, dt=0.1, seed=0):
    """Broad-band waves (40 components of 0.3 m, periods 8-30 s) for 60 s, then calm: the
    hull then decays freely (the locked-TMD checks of both engines). [m]"""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration + dt / 2, dt)
    eta = sum(
        0.3 * np.sin(2 * np.pi * t / p + rng.uniform(0, 2 * np.pi))
        for p in np.linspace(8.0, 30.0, 40)
    )
    eta *= np.where(t < 60.0, np.sin(np.pi * t / 60.0) ** 2, 0.0)
    return xr.DataArray(eta, coords={"time": t}, dims="time", name="Wave1Elev")
