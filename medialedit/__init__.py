"""medialedit: bend objects in raster images at their joints.

The geometry lives in :mod:`medialedit.core` (no Qt); the desktop editor in :mod:`medialedit.gui`;
the command line in :mod:`medialedit.cli`.
"""

__version__ = "0.1.0"
