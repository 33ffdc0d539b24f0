# SPDX-License-Identifier: MIT
"""The ``sim`` marker is enforced: a test without it may not start a simulator or synthesis tool.

``make test`` runs everything; ``make test-fast`` runs ``-m "not sim and not slow"`` (markers:
pyproject.toml). So that the split stays honest, every test not marked ``sim`` runs with
``subprocess.Popen`` replaced by :class:`tool_guard.ToolGuardPopen`.
"""

import subprocess

import pytest
from tool_guard import ToolGuardPopen


@pytest.fixture(autouse=True)
def _tools_need_the_sim_marker(request, monkeypatch):
    if request.node.get_closest_marker("sim") is None:
        monkeypatch.setattr(subprocess, "Popen", ToolGuardPopen)
