"""Every subcommand that writes checks its output path before the work starts: a bad path ends in
one line ``shockheat: error: cannot write ...`` naming the option, exit status 2, no traceback.

The kinds of bad path: a folder the process may not create files in, the wrong kind of thing
already there (a folder where a file is wanted, a file where a folder is wanted), and a path
under a regular file. Root ignores permission bits, so the read-only case is skipped when the
folder is still writable for this process and no folder the kernel refuses new files in (``/sys``)
stands in for it; the other kinds hold for root too.
"""

from __future__ import annotations

import os
import stat
import tempfile
from pathlib import Path

import pytest
import shockheat.demo
import shockheat.embed
import shockheat.optimize.command
import shockheat.reproduction
import shockheat.simulation
from shockheat.cli import main

#: (command line before the path, option, what the path must be, where the work is done).
COMMANDS = {
    "simulate --out": (["simulate", "--duration", "0.5", "--out"], "--out", "file", ".csv"),
    "simulate --plot": (["simulate", "--duration", "0.5", "--plot"], "--plot", "file", ".png"),
    "export-c --out": (["export-c", "--out"], "--out", "folder", ""),
    "reproduce-paper --out": (["reproduce-paper", "--quick", "--out"], "--out", "folder", ""),
    "demo --out": (["demo", "--out"], "--out", "folder", ""),
    "optimize --out": (["optimize", "--duration", "2", "--out"], "--out", "folder", ""),
}
#: The function each command's work starts with (module, attribute), replaced by a tripwire.
WORK = {
    "simulate --out": (shockheat.simulation, "simulate_to_file"),
    "simulate --plot": (shockheat.simulation, "simulate"),
    "export-c --out": (shockheat.embed, "export_c"),
    "reproduce-paper --out": (shockheat.reproduction, "run_study"),
    "demo --out": (shockheat.demo, "run_demo"),
    "optimize --out": (shockheat.optimize.command, "run"),
}
BAD_KINDS = ("read-only folder", "wrong kind already there", "under a file")


def _writable(folder: Path) -> bool:
    """Whether this process can create a file in ``folder`` (root can, whatever the mode)."""
    try:
        handle, name = tempfile.mkstemp(dir=folder)
    except OSError:
        return False
    os.close(handle)
    os.unlink(name)
    return True


def bad_path(tmp_path: Path, kind: str, want: str, suffix: str) -> Path:
    """A path of the bad ``kind`` for an output that must be a ``want`` (file or folder)."""
    name = f"out{suffix}"
    if kind == "read-only folder":
        folder = tmp_path / "read-only"
        folder.mkdir()
        folder.chmod(stat.S_IRUSR | stat.S_IXUSR)
        if _writable(folder):  # root: permission bits do not stop it; a folder the kernel refuses files in does
            system = Path("/sys")
            if not (system.is_dir() and not _writable(system)):
                pytest.skip("running as root without a read-only folder: the mode-0500 folder is still writable")
            folder = system
        return folder / name
    if kind == "wrong kind already there":
        there = tmp_path / name
        if want == "file":
            there.mkdir()  # a folder where the file should go
        else:
            there.write_text("a file where the folder should go\n")
        return there
    a_file = tmp_path / "run.csv"
    a_file.write_text("t [s]\n")
    return a_file / name


@pytest.fixture
def restore_modes(tmp_path):
    yield
    for path in tmp_path.rglob("*"):
        if path.is_dir():
            path.chmod(stat.S_IRWXU)


@pytest.mark.parametrize("kind", BAD_KINDS)
@pytest.mark.parametrize("command", list(COMMANDS))
def test_every_writing_command_refuses_a_bad_path_before_working(command, kind, tmp_path, monkeypatch, capsys,
                                                                 restore_modes):  # fmt: skip
    argv, option, want, suffix = COMMANDS[command]
    path = bad_path(tmp_path, kind, want, suffix)
    ran = []
    module, name = WORK[command]
    monkeypatch.setattr(module, name, lambda *args, **kwargs: ran.append(name))
    status = main([*argv, str(path)])
    err = capsys.readouterr().err
    assert status == 2
    assert ran == [], f"{command} started its work before checking {path}"
    assert err.startswith("shockheat: error: cannot write ") and err.count("\n") == 1, err
    assert f"({option})" in err and "Traceback" not in err


@pytest.mark.parametrize("kind", ("read-only folder", "under a file"))
def test_an_unwritable_model_cache_is_named_before_compiling(kind, tmp_path, monkeypatch, capsys, restore_modes):
    cache = bad_path(tmp_path, kind, "folder", "")
    monkeypatch.setenv("SHOCKHEAT_CACHE", str(cache))
    monkeypatch.setattr("shockheat.engine.models._models", {})  # no handle loaded earlier in this process
    compiled = []
    monkeypatch.setattr("shockheat.codegen.cache.c_compiler", lambda: compiled.append(1) or "cc")
    status = main(["simulate", "--effect", "coulomb_friction", "--duration", "0.5"])
    err = capsys.readouterr().err
    assert status == 2 and compiled == []
    assert err.startswith("shockheat: error: cannot write ") and "(SHOCKHEAT_CACHE)" in err, err
    assert not any(tmp_path.rglob("*.so"))


def test_a_json_data_path_is_refused_before_it_could_overwrite_the_sidecar(tmp_path, monkeypatch, capsys):
    ran = []
    monkeypatch.setattr(shockheat.simulation, "simulate", lambda *a, **k: ran.append(1))
    assert main(["simulate", "--out", str(tmp_path / "data.json")]) == 2
    err = capsys.readouterr().err
    assert "cannot write" in err and "ends in .csv" in err and ran == []
    assert list(tmp_path.iterdir()) == []


def test_reproduce_paper_checks_its_options_before_running(tmp_path, monkeypatch, capsys):
    ran = []
    monkeypatch.setattr(shockheat.reproduction, "run_study", lambda *a, **k: ran.append(1))
    for option, value, reason in (
        ("--dpi", "0", "dpi must be an integer >= 1"),
        ("--overlap", "1.5", "overlap must be a fraction in [0, 1)"),
        ("--seed", "-1", "seed must be an integer >= 0"),
        ("--threads", "0", "threads must be an integer >= 1"),
    ):
        assert main(["reproduce-paper", "--quick", option, value, "--out", str(tmp_path / "study")]) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"shockheat: error: {option}: {reason}") and err.count("\n") == 1, err
    assert ran == [] and not (tmp_path / "study").exists()


def test_a_bug_keeps_its_traceback(monkeypatch):
    # Only the user's mistakes become one line; a programming error must stay visible.
    def broken(*args, **kwargs):
        raise TypeError("a bug")

    monkeypatch.setattr(shockheat.simulation, "simulate", broken)
    monkeypatch.setattr(shockheat.simulation, "simulate_to_file", broken)  # the streamed path
    with pytest.raises(TypeError, match="a bug"):
        main(["simulate", "--duration", "0.5"])
