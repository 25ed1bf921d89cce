"""Output paths: checked before the work that fills them starts, written whole or not at all.

- :func:`check_output_file` and :func:`check_output_directory` find out whether a path can be
  written (no folder where a file is wanted, no file where a folder is wanted, no path under a
  file, a folder the process may create files in) without creating anything, and raise
  :class:`~shockheat.errors.OutputPathError` naming the path, the option it came from and why.
  Writability is probed by creating and removing a temporary file in the nearest existing
  folder, so the answer is the one the operating system will give (a read-only mount refuses
  everyone; permission bits do not stop root, and then the write itself succeeds too).
- :func:`atomic_files` hands out temporary names beside the targets and renames them onto the
  targets only when the block completes: an error or Ctrl-C (``KeyboardInterrupt``) inside the
  block leaves no partial file and no stale temporary, and a group of files (a CSV and its
  sidecar, the C export) appears together. :func:`write_text_atomic` is the one-file case.
"""

from __future__ import annotations

import contextlib
import os
import secrets
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path

from ..errors import OutputPathError

__all__ = [
    "atomic_files",
    "check_output_directory",
    "check_output_file",
    "replace_all",
    "temporary_beside",
    "write_text_atomic",
]

_TEMPORARY_SUFFIX = ".tmp"


def _where(path: Path, option: str | None) -> str:
    return f"{path} ({option})" if option else str(path)


def _nearest_existing(path: Path) -> Path:
    """``path`` or its closest ancestor that exists (``path`` made absolute first)."""
    current = Path(os.path.abspath(path))
    while not os.path.lexists(current):
        current = current.parent
    return current


def _probe_writable(folder: Path, path: Path, option: str | None) -> None:
    """Create and remove a temporary file in ``folder``; OutputPathError if the system refuses."""
    probe = folder / f".shockheat-probe-{secrets.token_hex(8)}{_TEMPORARY_SUFFIX}"
    try:
        os.close(os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
    except OSError as err:
        reason = err.strerror or type(err).__name__
        raise OutputPathError(
            f"cannot write {_where(path, option)}: the folder {folder} does not accept new files ({reason})",
            path=path,
            option=option,
        ) from None
    finally:
        with contextlib.suppress(OSError):  # absent when the system refused it
            probe.unlink()


def _check_ancestors(path: Path, option: str | None) -> Path:
    """The nearest existing ancestor of ``path``, which must be a folder; returns it."""
    ancestor = _nearest_existing(Path(os.path.abspath(path)).parent)
    if not ancestor.is_dir():
        raise OutputPathError(
            f"cannot write {_where(path, option)}: {ancestor} is a file, not a folder", path=path, option=option
        )
    return ancestor


def check_output_file(
    path: str | os.PathLike[str],
    option: str | None = None,
    *,
    suffixes: Sequence[str] | None = None,
    what: str = "file",
) -> Path:
    """Check that the file ``path`` can be written (created or replaced); return it as a Path.

    ``option`` (e.g. ``"--out"``) is named in the message; ``suffixes`` (e.g. ``(".csv",)``), when
    given, are the only name endings accepted for this kind of ``what`` (``"measurement CSV"``).
    Nothing is created. Raises :class:`~shockheat.errors.OutputPathError`.
    """
    path = Path(path)
    if path.is_dir():
        raise OutputPathError(
            f"cannot write {_where(path, option)}: it is an existing folder; give a file name", path=path, option=option
        )
    if suffixes is not None and not path.name.lower().endswith(tuple(s.lower() for s in suffixes)):
        raise OutputPathError(
            f"cannot write {_where(path, option)}: a {what} ends in {' or '.join(suffixes)}", path=path, option=option
        )
    _probe_writable(_check_ancestors(path, option), path, option)
    return path


def check_output_directory(
    path: str | os.PathLike[str], option: str | None = None, *, subfolders: Iterable[str] = ()
) -> Path:
    """Check that the folder ``path`` (and its ``subfolders``) can be created or written into.

    An existing file at ``path`` or at one of ``subfolders`` is refused; nothing is created.
    Raises :class:`~shockheat.errors.OutputPathError`; returns ``path`` as a Path.
    """
    path = Path(path)
    for folder in (path, *(path / name for name in subfolders)):
        if os.path.lexists(folder) and not folder.is_dir():
            raise OutputPathError(
                f"cannot write {_where(path, option)}: {folder} is an existing file, not a folder",
                path=path,
                option=option,
            )
    ancestor = path if path.is_dir() else _check_ancestors(path, option)
    _probe_writable(ancestor, path, option)
    return path


def _temporary_name(target: Path) -> Path:
    """A fresh name beside ``target``: hidden, with a random part and ``.tmp``."""
    return target.with_name(f".{target.name}.{secrets.token_hex(8)}{_TEMPORARY_SUFFIX}")


def _create_temporary(target: Path, created: list[Path]) -> None:
    """Create an empty temporary beside ``target`` (mode 0o666 less the umask, as a plain open
    gives) and record it in ``created``. The name is recorded before the file exists, so an
    interrupt at any point leaves nothing the cleanup does not know about."""
    while True:
        name = _temporary_name(target)
        created.append(name)
        try:
            os.close(os.open(name, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
            return
        except FileExistsError:  # another writer's temporary: not ours to remove
            created.pop()


def temporary_beside(target: str | os.PathLike[str], created: list[Path]) -> Path:
    """Create an empty temporary file beside ``target`` and return it; its name is appended to
    ``created`` before the file exists (for writers that keep a file open over a long run and
    put it in place with :func:`replace_all`)."""
    _create_temporary(Path(target), created)
    return created[-1]


def replace_all(pairs: Sequence[tuple[Path, Path]]) -> None:
    """Rename each ``(temporary, target)`` pair; should the renaming be interrupted, the
    targets already renamed are removed again, so a group never appears in part."""
    renamed: list[Path] = []
    try:
        for temporary, path in pairs:
            renamed.append(path)  # before the rename: an interrupt between the two is covered
            os.replace(temporary, path)
    except BaseException:
        for path in renamed:
            with contextlib.suppress(FileNotFoundError):
                path.unlink()
        raise


@contextlib.contextmanager
def atomic_files(*targets: str | os.PathLike[str]) -> Iterator[list[Path]]:
    """Temporary paths beside each of ``targets`` (in the same folder, created if missing),
    renamed onto the targets when the block completes and removed when it raises.

    ``with atomic_files("run.csv", "run.json") as (csv, sidecar): ...`` writes into ``csv`` and
    ``sidecar``; readers of ``run.csv`` see the old file or the complete new one, never a part.
    Should the renaming itself be interrupted, the targets already renamed are removed again,
    so a group never appears in part. An OSError while setting up (the folder cannot be
    created) is an :class:`~shockheat.errors.OutputPathError` naming the target.
    """
    paths = [Path(t) for t in targets]
    temporaries: list[Path] = []
    try:
        for path in paths:
            try:
                path.parent.mkdir(parents=True, exist_ok=True)
                _create_temporary(path, temporaries)
            except OSError as err:
                reason = err.strerror or type(err).__name__
                raise OutputPathError(f"cannot write {path}: {reason}", path=path) from None
        yield list(temporaries)
        replace_all(list(zip(temporaries, paths)))
    finally:
        for temporary in temporaries:
            with contextlib.suppress(FileNotFoundError):
                temporary.unlink()


def write_text_atomic(path: str | os.PathLike[str], text: str, encoding: str = "utf-8") -> Path:
    """Write ``text`` to ``path`` through a temporary file renamed when complete; return the path."""
    path = Path(path)
    with atomic_files(path) as (temporary,):
        temporary.write_text(text, encoding=encoding, newline="\n")
    return path
