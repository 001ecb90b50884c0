"""The surrogate's model, built from the OpenFAST base deck (DESIGN §3, surrogate-design note).

Everything comes from the deck that OpenFAST itself would run, read with ``openfast_io``
(:func:`fowtwin.deck.read_deck`):

* ElastoDyn mass properties with ElastoDyn's own discretisation -> rigid-body mass matrix
  about the platform reference point (PRP) (:mod:`fowtwin.model.mass`);
* the WAMIT files named by HydroDyn's ``PotFile``, dimensionalised with the deck's
  ``WtrDens``, ``Gravity`` and ``WAMITULEN`` (:mod:`fowtwin.model.wamit`);
* the gravity restoring ``-g sum(m z)`` (the ``.hst`` has its CoG at the origin);
* the MoorDyn file, linearised with MoorPy about the static equilibrium, and its line
  dynamics identified with MoorDyn (:mod:`fowtwin.model.mooring`);
* HydroDyn's ``AddBLin``/``AddBQuad`` (the quadratic part is linearised per case by the
  engine);
* the three vertical hull TMDs (positions from the deck's ``StC-Force-Col*.dat`` files) with
  the mass booking of option A: the TMD masses are taken out of the platform ballast, so the
  model with locked TMDs is exactly the deck (:func:`fowtwin.model.mass.ballast_without_tmds`,
  shared with the OpenFAST deck writer);
* a project-fitted radiation-memory state space (ERA of the impulse-response function,
  :mod:`fowtwin.model.radiation`).

:func:`fowtwin.model.build.build_model` returns all of it as one :class:`xarray.Dataset`
(``results/model/surrogate.nc``); complex data are split into ``_re``/``_im`` parts, and the
variables' ``units``/``long_name`` come from the registry ``variables.yaml`` when the dataset
is written.

Coordinates are OpenFAST's: x downwind along wave heading 0, z up, origin at the PRP on the
still-water line, pitch positive about +y (tower top towards +x). Hull DOFs are
``dof = (surge, heave, pitch)``.

Modules: ``wamit`` (WAMIT readers), ``mass`` (mass properties and ballast), ``mooring``
(MoorPy statics, equilibrium, MoorDyn line dynamics), ``radiation`` (IRF, ERA, natural
periods), ``build`` (the model dataset). This package file holds only the DOF constants, so
importing a submodule stays light.
"""

#: Hull degrees of freedom of the surrogate, in order.
DOFS = ("surge", "heave", "pitch")

#: Index of each hull DOF among WAMIT's six modes (0-based).
HULL_INDEX = (0, 2, 4)

__all__ = ["DOFS", "HULL_INDEX"]
