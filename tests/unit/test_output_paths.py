"""Output-path checks find every kind of bad path without creating anything; atomic writes leave
the old file or the complete new one, never a part, and files with the permissions a plain
``open`` would give."""

from __future__ import annotations

import os
import stat
import tempfile
from pathlib import Path

import pytest
from shockheat.errors import OutputPathError
from shockheat.io.output import atomic_files, check_output_directory, check_output_file, write_text_atomic


def _accepts_files(folder):
    try:
        handle, name = tempfile.mkstemp(dir=folder)
    except OSError:
        return False
    os.close(handle)
    os.unlink(name)
    return True


def _listing(root):
    return sorted(str(p.relative_to(root)) for p in root.rglob("*"))


def test_good_paths_pass_and_nothing_is_created(tmp_path):
    assert (
        check_output_file(tmp_path / "new" / "deeper" / "run.csv", "--out") == tmp_path / "new" / "deeper" / "run.csv"
    )
    check_output_directory(tmp_path / "study", "--out", subfolders=("figures", "tables"))
    (tmp_path / "old.csv").write_text("x\n")
    check_output_file(tmp_path / "old.csv")  # an existing file is replaced, not refused
    assert _listing(tmp_path) == ["old.csv"]


@pytest.mark.parametrize(
    ("make", "target", "reason"),
    [
        (lambda root: (root / "x.csv").mkdir(), "x.csv", "it is an existing folder"),
        (lambda root: (root / "run.csv").write_text(""), "run.csv/x.csv", "is a file, not a folder"),
        (lambda root: (root / "run.csv").write_text(""), "run.csv/a/b/x.csv", "is a file, not a folder"),
    ],
)
def test_bad_file_paths_name_path_option_and_reason(tmp_path, make, target, reason):
    make(tmp_path)
    before = _listing(tmp_path)
    with pytest.raises(OutputPathError, match=reason) as err:
        check_output_file(tmp_path / target, "--out")
    assert str(err.value).startswith(f"cannot write {tmp_path / target} (--out): ")
    assert err.value.option == "--out" and isinstance(err.value, OSError)
    assert _listing(tmp_path) == before


def test_bad_folder_paths_are_refused(tmp_path):
    (tmp_path / "file").write_text("")
    with pytest.raises(OutputPathError, match="is an existing file, not a folder"):
        check_output_directory(tmp_path / "file", "--out")
    with pytest.raises(OutputPathError, match="is a file, not a folder"):
        check_output_directory(tmp_path / "file" / "sub", "--out")
    (tmp_path / "study").mkdir()
    (tmp_path / "study" / "figures").write_text("")
    with pytest.raises(OutputPathError, match="figures is an existing file"):
        check_output_directory(tmp_path / "study", "--out", subfolders=("figures",))


def test_suffixes_are_enforced(tmp_path):
    with pytest.raises(OutputPathError, match=r"a measurement CSV ends in \.csv"):
        check_output_file(tmp_path / "data.json", "--out", suffixes=(".csv",), what="measurement CSV")
    check_output_file(tmp_path / "data.CSV", suffixes=(".csv",))


def test_a_folder_without_write_permission_is_refused(tmp_path):
    folder = tmp_path / "read-only"
    folder.mkdir()
    folder.chmod(stat.S_IRUSR | stat.S_IXUSR)
    try:
        if _accepts_files(folder):  # root: permission bits do not stop it; /sys refuses new files to root too
            if not (os.path.isdir("/sys") and not _accepts_files(Path("/sys"))):
                pytest.skip("running as root without a folder that refuses new files: the mode-0500 folder is writable")
            folder = Path("/sys")
        with pytest.raises(OutputPathError, match="does not accept new files"):
            check_output_file(folder / "x.csv", "--out")
        with pytest.raises(OutputPathError, match="does not accept new files"):
            check_output_directory(folder / "study", "--out")
    finally:
        folder.chmod(stat.S_IRWXU)


def test_atomic_files_appear_together_with_plain_permissions(tmp_path):
    umask = os.umask(0o022)
    try:
        with atomic_files(tmp_path / "sub" / "a.csv", tmp_path / "sub" / "a.json") as (csv, sidecar):
            csv.write_text("data\n")
            sidecar.write_text("{}\n")
            assert _listing(tmp_path / "sub") == sorted([csv.name, sidecar.name])  # only temporaries yet
    finally:
        os.umask(umask)
    assert _listing(tmp_path / "sub") == ["a.csv", "a.json"]
    assert stat.S_IMODE((tmp_path / "sub" / "a.csv").stat().st_mode) == 0o644  # 0o666 & ~0o022


def test_write_text_atomic_replaces_a_file_whole(tmp_path):
    path = tmp_path / "REPORT.md"
    path.write_text("old\n")
    assert write_text_atomic(path, "new\n") == path
    assert path.read_text() == "new\n" and _listing(tmp_path) == ["REPORT.md"]


def _fail_on_second_call(real, failure=KeyboardInterrupt, after=True):
    calls = []

    def wrapped(*args, **kwargs):
        calls.append(args)
        if len(calls) == 2 and not after:
            raise failure()
        result = real(*args, **kwargs)
        if len(calls) == 2:
            raise failure()
        return result

    return wrapped


def test_an_interrupt_just_after_a_temporary_is_created_leaves_nothing(tmp_path, monkeypatch):
    # Ctrl-C landing between creating the sidecar's temporary and remembering it.
    import shockheat.io.output as output

    monkeypatch.setattr(output.os, "open", _fail_on_second_call(os.open))
    with pytest.raises(KeyboardInterrupt), atomic_files(tmp_path / "run.csv", tmp_path / "run.json"):
        pass
    assert _listing(tmp_path) == []


def test_an_interrupt_between_the_renames_leaves_no_part_of_the_group(tmp_path, monkeypatch):
    # The CSV is renamed, Ctrl-C lands before the sidecar is: neither is left (a CSV without its
    # sidecar would read as a complete measurement).
    import shockheat.io.output as output

    monkeypatch.setattr(output.os, "replace", _fail_on_second_call(os.replace, after=False))
    with pytest.raises(KeyboardInterrupt), atomic_files(tmp_path / "run.csv", tmp_path / "run.json") as (a, b):
        a.write_text("t [s]\n")
        b.write_text("{}\n")
    assert _listing(tmp_path) == []
