# SPDX-License-Identifier: MIT
"""The installed namespace: every room is ``octofuzz.<room>``, nothing top-level but
``octofuzz``."""

from __future__ import annotations

import fnmatch
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
SETUPTOOLS = PYPROJECT["tool"]["setuptools"]


def test_every_package_folder_is_listed_under_its_installed_name():
    package_dir = SETUPTOOLS["package-dir"]
    expected = set()
    for name, folder in package_dir.items():
        for init in (ROOT / folder).rglob("__init__.py"):
            rel = init.parent.relative_to(ROOT / folder)
            expected.add(".".join([name, *rel.parts]))
    assert set(SETUPTOOLS["packages"]) == expected


def test_only_octofuzz_is_top_level():
    assert {name.split(".")[0] for name in SETUPTOOLS["packages"]} == {"octofuzz"}
    assert set(SETUPTOOLS["package-dir"].values()) >= {"golden", "hw", "sim"}


def test_bare_room_names_are_not_importable_outside_the_checkout(tmp_path):
    """In the installed environment (cwd outside the checkout) ``import sim`` fails and
    ``import octofuzz.sim`` works: a user's own ``sim`` module cannot collide with ours."""
    probe = (
        "import importlib.util, sys\n"
        "bare = [n for n in ('golden', 'hw', 'sim', 'vision', 'flight', 'harvester', 'explore',"
        " 'bench') if importlib.util.find_spec(n) is not None]\n"
        "import octofuzz.golden.spec, octofuzz.hw.build, octofuzz.sim.runner, octofuzz.vision\n"
        "print(bare)\n"
    )
    env = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path)}
    run = subprocess.run(
        [sys.executable, "-c", probe], cwd=tmp_path, env=env, capture_output=True, text=True
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == "[]"


def test_every_data_file_of_a_room_is_shipped():
    """Non-Python files tracked in a room (specs, configs, SV properties, the C++ harness)
    match a package-data glob, so a wheel install finds them."""
    tracked = subprocess.run(
        ["git", "ls-files", *SETUPTOOLS["package-dir"].values()],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    globs = {
        SETUPTOOLS["package-dir"][name]: patterns
        for name, patterns in SETUPTOOLS["package-data"].items()
    }
    missing = []
    for rel in tracked:
        if rel.endswith(".py"):
            continue
        folder, _, inner = rel.partition("/")
        # setuptools' "**/" spans folders; fnmatch's "*" does too
        if not any(fnmatch.fnmatch(inner, p.replace("**/", "*")) for p in globs.get(folder, [])):
            missing.append(rel)
    assert missing == []
