"""The "how this was made" facts of a report: the model, the files, software versions and date."""

from __future__ import annotations

import datetime as _dt
import importlib.metadata
import os
import platform
from collections.abc import Mapping, Sequence

from .document import Facts

__all__ = ["SOFTWARE", "made_with", "software_versions"]

#: The distributions whose versions a report names (those the numbers pass through).
SOFTWARE = ("shockheat", "numpy", "scipy", "casadi", "matplotlib")


def software_versions(distributions: Sequence[str] = SOFTWARE) -> dict[str, str]:
    """Python's and each installed distribution's version ("not installed" when absent)."""
    versions = {"Python": platform.python_version()}
    for name in distributions:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def made_with(
    *,
    model: str,
    files: Mapping[str, str | os.PathLike[str]] | None = None,
    settings: Mapping[str, str] | None = None,
    command: str | None = None,
    created: _dt.datetime | None = None,
) -> Facts:
    """The provenance facts: ``model`` (its description), ``files`` (role -> path, e.g.
    ``{"measurement": "drive.csv"}``), ``settings`` (label -> text with its unit), the
    ``command`` that made the report, the software versions and the date ``created``
    (default: now, in UTC, to the second)."""
    when = created or _dt.datetime.now(_dt.UTC).replace(microsecond=0)
    items: dict[str, str] = {"model": model}
    items.update({f"file ({role})": os.fspath(path) for role, path in (files or {}).items()})
    items.update(settings or {})
    if command:
        items["command"] = command
    items["software"] = ", ".join(f"{name} {version}" for name, version in software_versions().items())
    items["created"] = when.isoformat()
    return Facts(items, title="How this was made")
