"""Fixtures of the deformation tests."""

import pytest

from tests.core.deform._deform import make_tee


@pytest.fixture(scope="module")
def tee():
    """A square body with a 10 px half-width arm to x = 180 along y = 60, and its full skeleton."""
    return make_tee()
