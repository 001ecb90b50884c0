"""Physical constants used across fowtwin (SI units)."""

#: Standard gravity [m s-2] (also the OpenFAST deck's ``Gravity``); the CGPM value, equal to
#: ``scipy.constants.g``, written out so that importing fowtwin does not import scipy.
GRAVITY = 9.80665

#: Sea-water density [kg m-3] of the IEA-15-240-RWT-UMaineSemi deck (SeaState ``WtrDens``).
WATER_DENSITY = 1025.0
