"""Shared test set-up: headless Qt, the hypothesis profiles and the markers that follow from a test's place.

Profiles: ``ci`` (default, bounded time), ``long`` (manual runs: ``HYPOTHESIS_PROFILE=long python -m pytest``) and
``mutation`` (a few examples per property, for the mutation run of docs/testing.md).

Markers (registered in pyproject.toml, ``--strict-markers``): everything under ``tests/gui`` is ``gui``; the soak
tests are ``soak`` and ``slow``; other tests over about 2 s carry ``@pytest.mark.slow`` themselves.
"""

import os
from pathlib import Path

import pytest

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from hypothesis import HealthCheck, Phase, settings  # noqa: E402

settings.register_profile(
    "ci", max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True
)
settings.register_profile(
    "long", max_examples=2000, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile(
    "mutation", max_examples=8, deadline=None, suppress_health_check=list(HealthCheck), derandomize=True,
    database=None, phases=[Phase.explicit, Phase.generate], report_multiple_bugs=False,  # no shrinking: killed at once
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

_HERE = Path(__file__).resolve().parent

# Tests in other engineers' modules measured over about 2 s (``--durations=40``), marked here rather than in each
# module; a test id matches when it starts with an entry (so every parameter of a test is covered).
_SLOW = (
    "cli/test_boundary_cli.py::test_subprocess_success_and_refusal",
    "cli/test_outputs.py::test_a_closed_pipe_ends_quietly",
    "cli/test_main.py::test_module_entry_point_runs_as_a_process",
    "cli/test_refusals.py::test_any_session_structure_loads_or_is_one_session_error",
    "test_examples.py::test_make_examples_regenerates_the_committed_images",
)


def pytest_collection_modifyitems(config, items):
    """Mark by place: ``gui`` for tests/gui; ``soak`` and ``slow`` for the soak modules; ``slow`` for :data:`_SLOW`."""
    for item in items:
        try:
            rel = Path(str(item.fspath)).resolve().relative_to(_HERE)
        except ValueError:
            continue
        if rel.parts[0] == "gui":
            item.add_marker(pytest.mark.gui)
        if "soak" in rel.name:
            item.add_marker(pytest.mark.soak)
            item.add_marker(pytest.mark.slow)
        if f"{rel.as_posix()}::{item.name}".startswith(_SLOW):
            item.add_marker(pytest.mark.slow)
