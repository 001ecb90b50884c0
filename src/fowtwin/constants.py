"""Physical constants used across fowtwin (SI units)."""

from scipy import constants as _c

#: Standard gravity [m s-2] (also the OpenFAST deck's ``Gravity``).
GRAVITY = _c.g

#: Sea-water density [kg m-3] of the IEA-15-240-RWT-UMaineSemi deck (SeaState ``WtrDens``).
WATER_DENSITY = 1025.0
