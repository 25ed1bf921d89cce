"""Finding parameter sets: shipped TOML files, installed packages' entry points, paths.

An installed package offers parameter sets through the entry-point group
``shockheat.parameter_sets``; an entry point may load a path to a TOML file (``str`` or
:class:`~pathlib.Path`), a :class:`ParameterSet`, or a callable returning either::

    [project.entry-points."shockheat.parameter_sets"]
    my-car = "my_pkg.vehicles:my_car"
"""

from __future__ import annotations

import difflib
import functools
from collections.abc import Callable
from importlib import metadata, resources
from importlib.resources.abc import Traversable
from pathlib import Path

from ..errors import ParameterError
from .parameter_set import ParameterSet

#: The entry-point group installed packages register parameter sets under.
ENTRY_POINT_GROUP = "shockheat.parameter_sets"


@functools.cache
def _shipped() -> dict[str, Traversable]:
    """The sets shipped in the package's ``sets/`` folder, by name (listed once per process)."""
    folder = resources.files(__package__) / "sets"
    return {p.name[: -len(".toml")]: p for p in folder.iterdir() if p.name.endswith(".toml")}


def _entry_points() -> dict[str, metadata.EntryPoint]:
    return {entry.name: entry for entry in metadata.entry_points(group=ENTRY_POINT_GROUP)}


def available_parameter_sets() -> list[str]:
    """Names of the parameter sets shipped with shockheat and offered by installed packages."""
    return sorted(set(_shipped()) | set(_entry_points()))


def _from_entry_point(entry: metadata.EntryPoint) -> ParameterSet:
    loaded: object = entry.load()
    if callable(loaded) and not isinstance(loaded, ParameterSet):
        factory: Callable[[], object] = loaded
        loaded = factory()
    if isinstance(loaded, ParameterSet):
        return loaded
    if isinstance(loaded, (str, Path)):
        return ParameterSet.from_file(loaded)
    raise ParameterError(
        f"entry point {entry.name} = {entry.value} of {ENTRY_POINT_GROUP} gives {type(loaded).__name__}, "
        "not a path, a ParameterSet or a callable returning one",
        source=ENTRY_POINT_GROUP, key=entry.name,
    )  # fmt: skip


#: Parameter files read so far, by (path, device, inode, modification time [ns], size [bytes]): a
#: file is parsed again only when it changes. Sets are immutable, so one object serves every caller.
_read_files: dict[tuple[str, int, int, int, int], ParameterSet] = {}


def _read_file(path: Path) -> ParameterSet:
    try:
        stat = path.stat()
        key = (str(path), stat.st_dev, stat.st_ino, stat.st_mtime_ns, stat.st_size)
    except OSError:
        return ParameterSet.from_file(path)  # says what is wrong with the path
    cached = _read_files.get(key)
    if cached is None:
        cached = _read_files[key] = ParameterSet.from_file(path)
    return cached


def load_parameter_set(name_or_path: str | Path | ParameterSet) -> ParameterSet:
    """A parameter set by name (shipped, e.g. ``"zastava1100-paper"``, or from an installed
    package's entry point) or a TOML file by path."""
    if isinstance(name_or_path, ParameterSet):
        return name_or_path
    shipped = _shipped()
    key = str(name_or_path)
    if key in shipped:
        with resources.as_file(shipped[key]) as path:
            return _read_file(path)
    installed = _entry_points()
    if key in installed:
        return _from_entry_point(installed[key])
    path = Path(key)
    if path.suffix == ".toml" or path.exists():
        return _read_file(path)
    known = available_parameter_sets()
    nearest = difflib.get_close_matches(key, known, n=1)
    hint = f" (did you mean {nearest[0]!r}?)" if nearest else ""
    raise ParameterError(f"unknown parameter set {key!r}{hint}; available sets: {', '.join(known)}", key=key)
