"""From the surrogate's linear state to fowtwin's channels: one table for every path.

The linear outputs ("rows") are ``("q", d)`` hull displacements (surge, heave, pitch about
the static equilibrium), ``("qd", d)`` and ``("qdd", d)`` their velocities and
accelerations, ``("u", i)``, ``("ud", i)`` and ``("udd", i)`` TMD strokes and their
velocities and accelerations, and ``("twr", 0)`` the inertial part of TwrBsMyt. :data:`CHANNEL_TABLE` says which rows each
channel needs and how it is assembled; the time-domain output matrices
(:func:`output_matrices`), the frequency-domain rows (:func:`fd_rows`) and the channel
assembly (:func:`assemble`) all read it.
"""

from __future__ import annotations

import numpy as np

from fowtwin.engines import CHANNELS, TMDS
from fowtwin.engines.surrogate.model import N_HULL, N_Q

__all__ = [
    "CHANNEL_TABLE",
    "VELOCITY_ROWS",
    "assemble",
    "channel_names",
    "fd_rows",
    "feedthrough",
    "output_matrices",
    "row_plan",
]

#: Channel -> (kind, index): ``eta`` the elevation; ``hull``/``pitch`` hull DOF ``index``;
#: ``twr`` the tower-base moment; ``ZQ``/``ZQD``/``Fzi`` of TMD ``index`` (0-based).
CHANNEL_TABLE = {
    "Wave1Elev": ("eta", 0),
    "PtfmSurge": ("hull", 0),
    "PtfmHeave": ("hull", 1),
    "PtfmPitch": ("pitch", 2),
    "TwrBsMyt": ("twr", 2),
    **{f"SStC{n}_{q}": (q, n - 1) for q in ("ZQ", "ZQD", "Fzi") for n in TMDS},
}

#: Rows each channel kind needs, given its (mirrored) index i.
_KIND_ROWS = {
    "eta": lambda i: (),
    "hull": lambda i: (("q", i),),
    "pitch": lambda i: (("q", i),),
    "twr": lambda i: (("twr", 0), ("q", 2)),
    "ZQ": lambda i: (("u", i),),
    "ZQD": lambda i: (("ud", i),),
    "Fzi": lambda i: (("u", i), ("ud", i)),
}

#: State index of row kinds that pick one state: offset + index.
_STATE_OFFSET = {"q": 0, "u": N_HULL, "ud": N_Q + N_HULL, "qd": N_Q}

#: Generalised coordinate of the acceleration row kinds: offset + index (a row of the
#: state equation, with the hull force's direct term in :func:`feedthrough`).
_ACCELERATION_OFFSET = {"qdd": 0, "udd": N_HULL}

#: Rows of the hull velocities (surge, heave, pitch), for the drag windows of a start away
#: from the equilibrium (:func:`fowtwin.engines.surrogate.cases._windowed_drag`).
VELOCITY_ROWS = [("qd", 0), ("qd", 1), ("qd", 2)]


def channel_names(channels):
    """The requested channels as a list (``None`` = all :data:`fowtwin.engines.CHANNELS`).

    Raises
    ------
    KeyError
        For a channel the surrogate does not produce.
    """
    if channels is None:
        return list(CHANNELS)
    unknown = [c for c in channels if c not in CHANNELS]
    if unknown:
        raise KeyError(f"unknown channel(s) {unknown}; known: {list(CHANNELS)}")
    return list(channels)


def _mirror(m):
    """TMD index -> index whose rows it reads: TMD 3 mirrors TMD 2 (same x, K and C)."""
    return {0: 0, 1: 1, 2: 1 if abs(m.x_tmd[2] - m.x_tmd[1]) < 1e-9 else 2}


def _row_index(m, kind, i):
    return _mirror(m)[i] if kind in ("ZQ", "ZQD", "Fzi") else i


def row_plan(m, names):
    """The linear rows the channels ``names`` need, in first-use order."""
    rows = []
    for name in names:
        kind, i = CHANNEL_TABLE[name]
        for row in _KIND_ROWS[kind](_row_index(m, kind, i)):
            if row not in rows:
                rows.append(row)
    return rows


def _tower_coef(m):
    """TwrBsMyt inertial part per hull acceleration: ``(-S, Sx, -J) - S_q t`` (the
    condensed tower deflection ``q_t = t . q`` adds ``-S_q q_t''``)."""
    s_, sx, j_ = m.tower
    t, s_q, _g_q = m.tower_flex
    return np.array([-s_, sx, -j_]) - s_q * t


def output_matrices(m, a, rows):
    """State-to-output rows C (the hull-force term is :func:`feedthrough`, the same for
    every K and C); ``twr`` is ``-S x'' + Sx z'' - J th''``.

    ``a`` may be one (n, n) or a stack (P, n, n): C is (rows, n) or (P, rows, n).
    """
    n = a.shape[-1]
    c = np.zeros(a.shape[:-2] + (len(rows), n))
    for r, (kind, i) in enumerate(rows):
        if kind == "twr":
            c[..., r, :] = _tower_coef(m) @ a[..., N_Q : N_Q + 3, :]
        elif kind in _ACCELERATION_OFFSET:
            c[..., r, :] = a[..., N_Q + _ACCELERATION_OFFSET[kind] + i, :]
        else:
            c[..., r, _STATE_OFFSET[kind] + i] = 1.0
    return c


def feedthrough(m, rows):
    """Direct hull-force term D (rows, 3) of the output rows (``twr`` and the
    accelerations have one)."""
    d = np.zeros((len(rows), N_HULL))
    for r, (kind, i) in enumerate(rows):
        if kind == "twr":
            d[r] = _tower_coef(m) @ m.mass_inv[:3, :N_HULL]
        elif kind in _ACCELERATION_OFFSET:
            d[r] = m.mass_inv[_ACCELERATION_OFFSET[kind] + i, :N_HULL]
    return d


def fd_rows(m, out, rows, q, u, band, rec):
    """Time series (rows, P, t) of the output rows, written into ``out``, from the
    frequency-domain hull responses q (P, nb, 3) and strokes u (P, nb, 3) on ``band``."""
    coef = _tower_coef(m)
    wb = band.w
    full = np.zeros((q.shape[0], rec.n_f // 2 + 1), complex)
    for r, (kind, i) in enumerate(rows):
        if kind == "twr":
            x = -(wb**2)[None, :] * (q @ coef)
        elif kind == "ud":
            x = 1j * wb[None, :] * u[..., i]
        elif kind == "u":
            x = u[..., i]
        else:
            x = q[..., i]
        full[:, band.index] = x
        out[r] = np.fft.irfft(full, n=rec.n_f, axis=1)[:, : rec.n_steps] * (
            rec.n_f / rec.n
        )


def assemble(m, rows, y, names, k_t, c_t, eta_t):
    """Channels from the linear rows: equilibrium, units, TwrBsMyt gravity part, Fzi.

    y : (..., n_rows) row outputs; k_t, c_t : (..., 3) K and C at each sample; eta_t the
    elevation on the output grid.
    """
    s_, sx, _j = m.tower
    q0 = m.equilibrium

    def row(kind, i):
        return y[..., rows.index((kind, i))]

    data = {}
    for name in names:
        kind, n = CHANNEL_TABLE[name]
        i = _row_index(m, kind, n)
        if kind == "eta":
            data[name] = eta_t
        elif kind == "hull":
            data[name] = row("q", i) + q0[i]
        elif kind == "pitch":
            data[name] = np.rad2deg(row("q", i) + q0[i])
        elif kind == "twr":
            th = row("q", 2) + q0[2]
            t, _s_q, g_q = m.tower_flex
            gravity = m.g * (sx * np.cos(th) + s_ * np.sin(th))
            for j in np.flatnonzero(t * g_q):  # the condensed mode's deflection, t.q
                gravity += (g_q * t[j]) * (row("q", j) + q0[j])
            data[name] = (row("twr", 0) + gravity) / 1000.0  # kN m
        elif kind == "ZQ":
            data[name] = row("u", i)
        elif kind == "ZQD":
            data[name] = row("ud", i)
        else:  # Fzi: the spring-damper force K u + C u'
            data[name] = k_t[..., n] * row("u", i) + c_t[..., n] * row("ud", i)
    return data
