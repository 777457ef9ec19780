"""The optional native core: Boost.Polygon's segment Voronoi diagram and the boundary's funnel in C++.

``core`` is the compiled module ``medialedit._native._core`` when it was built and may be used, else ``None``;
the stages then take their pure path (pyvoronoi and the Python funnel), which gives identical results.
``MEDIALEDIT_CORE=pure`` forces the pure path (read once, at the first import); ``MEDIALEDIT_CORE=native``
makes a missing native core an error instead of a fallback (an ImportError); any other value warns and
means ``auto``. :func:`description` says which core is in use,
for ``medialedit --version``.
"""

from __future__ import annotations

import os
import warnings
from types import ModuleType

#: The environment variable that picks the core: ``pure``, ``native``, or unset / ``auto``.
ENV = "MEDIALEDIT_CORE"


def _load() -> tuple[ModuleType | None, str]:
    """(the native module or None, why not)."""
    choice = os.environ.get(ENV, "auto").strip().lower() or "auto"
    if choice not in ("auto", "native", "pure"):
        warnings.warn(f"{ENV}={choice!r} is not 'pure', 'native' or 'auto'; using 'auto'", stacklevel=2)
        choice = "auto"
    if choice == "pure":
        return None, f"{ENV}=pure"
    try:
        from medialedit._native import _core
    except ImportError as err:
        if choice == "native":
            raise ImportError(f"{ENV}=native but the native core cannot be loaded: {err}") from err
        return None, "not built"
    return _core, ""


core, _why_not = _load()


def description() -> str:
    """Which core is in use, in a few words: ``native core (C++, Boost 1.85)``, or ``pure core (...)`` with the
    reason (``native core not built`` or ``MEDIALEDIT_CORE=pure``)."""
    if core is not None:
        return f"native core (C++, Boost {core.BOOST_VERSION.replace('_', '.')})"
    return f"pure core ({'native core ' if _why_not == 'not built' else ''}{_why_not})"
