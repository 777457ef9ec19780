"""Fixtures of the native-core cross-checks: the core itself (or a skip, or a failure under
``MEDIALEDIT_CORE=native``), and a switch that runs one call on both paths."""

from __future__ import annotations

import os

import pytest

from medialedit import _native


@pytest.fixture(scope="session")
def native():
    """The compiled core; the tests are skipped without it, unless MEDIALEDIT_CORE=native asks for it (CI)."""
    if _native.core is None:
        if os.environ.get(_native.ENV, "").lower() == "native":
            pytest.fail("MEDIALEDIT_CORE=native but the native core is not loaded")
        pytest.skip("the native core is not built (pure path only)")
    return _native.core


@pytest.fixture(scope="session")
def switch(native):
    """``switch(fn, *args)`` -> (native result, pure result): the same call on both paths (session-scoped, and
    the core is put back after every call, so hypothesis's examples cannot leak into each other)."""

    def both(fn, *args, **kwargs):
        try:
            _native.core = native
            on_native = fn(*args, **kwargs)
            _native.core = None
            on_pure = fn(*args, **kwargs)
        finally:
            _native.core = native
        return on_native, on_pure

    return both
