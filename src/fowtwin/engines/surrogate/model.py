"""The surrogate's model: a NumPy view of ``results/model/surrogate.nc`` (DESIGN §3).

The dataset is written by :func:`fowtwin.model.build.build_model` from the base deck: rigid-body
mass and hydrostatic matrices, the infinite-frequency added mass and the radiation-memory
state space fitted by ERA (Juang & Pappa 1985), first-order excitation and the full
difference-frequency QTF of WAMIT, HydroDyn's linear and quadratic drag, the mooring's
linearisation, and the TMD masses and positions.

References
----------
.. [1] Juang, J.-N. and Pappa, R. S. (1985). An eigensystem realization algorithm for modal
   parameter identification and model reduction. Journal of Guidance, Control, and
   Dynamics 8(5), 620-627. https://doi.org/10.2514/3.20031
.. [2] WAMIT, Inc. (2020). WAMIT User Manual, version 7.4. https://www.wamit.com/manual.htm
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
import xarray as xr

from fowtwin import __version__
from fowtwin.engines import TMDS

__all__ = ["N_HULL", "N_Q", "N_TMD", "SurrogateModel", "load_model"]

#: Hull degrees of freedom (surge, heave, pitch), TMD strokes, and their sum.
N_HULL = 3
N_TMD = len(TMDS)
N_Q = N_HULL + N_TMD


# --------------------------------------------------------------------------------------
# model
# --------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class SurrogateModel:
    """NumPy view of a model dataset from :func:`fowtwin.model.build.build_model`.

    Use :func:`load_model` to create one; it is immutable and caches derived matrices
    (cached properties) and per-record results (:meth:`lru`) on itself, so no cache can
    outlive its model or be found again under a reused ``id``.
    """

    ds: xr.Dataset
    _caches: dict = field(default_factory=dict, init=False, repr=False)

    def lru(self, name, key, make, size=8):
        """``make()`` cached under ``key`` in this model's least-recently-used cache
        ``name`` of at most ``size`` entries."""
        cache = self._caches.setdefault(name, OrderedDict())
        if key in cache:
            cache.move_to_end(key)
            return cache[key]
        value = make()
        cache[key] = value
        while len(cache) > size:
            cache.popitem(last=False)
        return value

    @cached_property
    def hash(self):
        return str(self.ds.attrs.get("model_hash", "unknown"))

    @cached_property
    def version(self):
        """``engine_version`` string: fowtwin version + model hash."""
        return f"{__version__}+model.{self.hash}"

    def _v(self, name):
        return np.asarray(self.ds[name].values, dtype=float)

    @cached_property
    def g(self):
        return float(self.ds["gravity"])

    @cached_property
    def m_tmd(self):
        return self._v("tmd_mass")

    @cached_property
    def x_tmd(self):
        return self._v("tmd_x")

    @cached_property
    def z_tmd(self):
        return self._v("tmd_z")

    @cached_property
    def v_tmd(self):
        """Hull vertical displacement at TMD column i per hull DOF: (3 tmd, 3 dof)."""
        return np.stack([np.array([0.0, 1.0, -x]) for x in self.x_tmd])

    @cached_property
    def mass_hull(self):
        """Hull mass incl. locked TMD masses, A_inf and mooring-line inertia (3x3)."""
        return (
            self._v("mass_matrix")
            + self._v("added_mass_inf")
            + self._v("mooring_added_mass")
            + self._optional("tower_mass_correction", (3, 3))
        )

    @cached_property
    def mass(self):
        """6x6 mass matrix in (surge, heave, pitch, u1, u2, u3)."""
        m = np.zeros((N_Q, N_Q))
        m[:3, :3] = self.mass_hull
        for i in range(N_TMD):
            m[:3, 3 + i] = m[3 + i, :3] = self.m_tmd[i] * self.v_tmd[i]
            m[3 + i, 3 + i] = self.m_tmd[i]
        return m

    @cached_property
    def mass_inv(self):
        return np.linalg.inv(self.mass)

    @cached_property
    def mass_locked_inv(self):
        return np.linalg.inv(self.mass_hull)

    @cached_property
    def stiffness_hull(self):
        """Restoring stiffness incl. the condensed tower's gravity softening (3x3)."""
        return self._v("restoring_stiffness") + self._optional(
            "tower_stiffness_correction", (3, 3)
        )

    def _optional(self, name, shape):
        """A model variable, or zeros for a model built before it existed."""
        return self._v(name) if name in self.ds else np.zeros(shape)

    @cached_property
    def tower_flex(self):
        """Condensed tower mode: (deflection per hull DOF t (3,), S_q [kg m], G_q [N])."""
        return (
            self._optional("tower_deflection", (3,)),
            float(self.ds["twr_Sq"]) if "twr_Sq" in self.ds else 0.0,
            float(self.ds["twr_Gq"]) if "twr_Gq" in self.ds else 0.0,
        )

    @cached_property
    def damping_hull(self):
        """Linear hull damping without drag: AddBLin + mooring-line damping (3x3)."""
        return self._v("linear_damping") + self._v("mooring_damping")

    @cached_property
    def bquad(self):
        return self._v("quadratic_damping")

    @cached_property
    def line_wave_damping(self):
        """In-wave mooring-line damping: (increment (3x3) at the reference fairlead velocity,
        reference velocity s_ref [m s-1], calm velocity scale s_c [m s-1], fairleads (n, 3)
        [m]); ``None`` for a model built without it (quasi-static or calm-only lines)."""
        if "mooring_wave_damping" not in self.ds:
            return None
        return (
            self._v("mooring_wave_damping"),
            float(self.ds["mooring_wave_velocity"]),
            float(self.ds["mooring_calm_velocity"]),
            self._v("fairlead_position"),
        )

    @cached_property
    def radiation(self):
        return self._v("radiation_A"), self._v("radiation_B"), self._v("radiation_C")

    @cached_property
    def radiation_modal(self):
        a, b, c = self.radiation
        lam, vec = np.linalg.eig(a)
        return lam, c @ vec, np.linalg.solve(vec, b)

    def radiation_kernel(self, omega):
        """Memory transfer ``K(i w) = C (i w - A)^-1 B`` on ``omega`` -> (n, 3, 3)."""
        lam, cv, vb = self.radiation_modal
        d = 1.0 / (1j * np.asarray(omega)[:, None] - lam[None, :])
        outer = (cv.T[:, :, None] * vb[:, None, :]).reshape(lam.size, -1)  # (m, 3*3)
        return (d @ outer).reshape(d.shape[0], cv.shape[0], vb.shape[1])

    @cached_property
    def equilibrium(self):
        return self._v("equilibrium")

    @cached_property
    def deck_initial_offset(self):
        """The deck's initial platform pose (ElastoDyn PtfmSurge/Heave/Pitch) less the
        static equilibrium: where an OpenFAST run starts, as a displacement (3,) [m, m,
        rad]; zero for a model without ``deck_initial_pose``."""
        if "deck_initial_pose" not in self.ds:
            return np.zeros(N_HULL)
        return self._v("deck_initial_pose") - self.equilibrium

    @cached_property
    def excitation(self):
        return self._v("excitation_omega"), self._v("excitation_re") + 1j * self._v(
            "excitation_im"
        )

    @cached_property
    def qtf(self):
        w = self._v("qtf_omega1")
        t = self._v("qtf_re") + 1j * self._v("qtf_im")
        return w, t

    @cached_property
    def tower(self):
        return (
            float(self.ds["twr_S"]),
            float(self.ds["twr_Sx"]),
            float(self.ds["twr_J"]),
        )

    @cached_property
    def diff_cutoff(self):
        hi = float(self.ds["diff_cutoff_high"])
        return float(self.ds["diff_cutoff_low"]), (hi if hi > 0 else np.inf)


#: Recently loaded models (at most 4 each, newest last): files by (resolved path, mtime);
#: in-memory datasets by ``id``, checked against the model's own ``ds`` (the entry holds
#: the dataset, so its id cannot be reused while the entry lives).
_FILE_MODELS: OrderedDict = OrderedDict()
_DATASET_MODELS: OrderedDict = OrderedDict()


def load_model(model):
    """A :class:`SurrogateModel` from a path, a dataset or a model (cached).

    Parameters
    ----------
    model : str, path-like, xarray.Dataset or SurrogateModel
        ``results/model/surrogate.nc`` or the dataset of :func:`fowtwin.model.build.build_model`.

    Returns
    -------
    SurrogateModel
        The same object for the same unchanged file or the same live dataset.

    Raises
    ------
    TypeError
        For any other type.
    """
    if isinstance(model, SurrogateModel):
        return model
    if isinstance(model, (str, Path)):
        key = (str(Path(model).resolve()), Path(model).stat().st_mtime_ns)
        return _remember(_FILE_MODELS, key, lambda: SurrogateModel(_read(model)))
    if isinstance(model, xr.Dataset):
        found = _DATASET_MODELS.get(id(model))
        if found is not None and found.ds is not model:
            del _DATASET_MODELS[id(model)]
        return _remember(_DATASET_MODELS, id(model), lambda: SurrogateModel(model))
    raise TypeError(
        f"model must be a path to surrogate.nc, an xarray.Dataset or a SurrogateModel, "
        f"got {type(model).__name__}"
    )


def _read(path):
    from fowtwin.io import read_dataset

    return read_dataset(path, required=("mass_matrix", "radiation_A", "qtf_re"))


def _remember(cache, key, make, size=4):
    if key not in cache:
        cache[key] = make()
    cache.move_to_end(key)
    while len(cache) > size:
        cache.popitem(last=False)
    return cache[key]
