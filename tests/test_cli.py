"""The command line: every command named in thesis_lib.__main__ exists and explains itself."""

import subprocess
import sys

import pytest

from thesis_lib.__main__ import COMMANDS


def _run(*args):
    return subprocess.run([sys.executable, "-m", "thesis_lib", *args], capture_output=True, text=True, timeout=120)


def test_top_level_help_lists_every_command():
    r = _run("--help")
    assert r.returncode == 0
    for name in COMMANDS:
        assert name in r.stdout


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_command_has_help(command):
    r = _run(command, "--help")
    assert r.returncode == 0, r.stderr
    assert f"python -m thesis_lib {command}" in r.stdout


def test_unknown_command_is_refused():
    r = _run("frobnicate")
    assert r.returncode == 2 and "invalid choice" in r.stderr
