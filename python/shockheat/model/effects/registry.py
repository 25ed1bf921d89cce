"""The open registry of effects: by decorator in-process, by entry point for installed packages.

* ``@register_effect`` on an :class:`~shockheat.model.effects.Effect` subclass registers it under
  its ``name``;
* an installed package registers effects through the entry-point group ``shockheat.effects``
  (``[project.entry-points."shockheat.effects"]  my_effect = "my_pkg.effects:MyEffect"``); the
  group is read when an effect is first looked up by name, and again when a name is not found.

:func:`effect_by_name` resolves a name to a fresh instance and refuses an unknown name with the
known ones and the nearest.
"""

from __future__ import annotations

import difflib
from importlib import metadata
from typing import TypeVar

from ...errors import InputError
from .base import Effect

#: The entry-point group installed packages register effect classes under.
ENTRY_POINT_GROUP = "shockheat.effects"

_registry: dict[str, type[Effect]] = {}
_loaded_entry_points: set[str] = set()

E = TypeVar("E", bound=type[Effect])


def register_effect(cls: E) -> E:
    """Class decorator: register the :class:`Effect` subclass ``cls`` under ``cls.name``.

    Registering the same class twice is harmless; another class under a taken name is refused.
    """
    if not (isinstance(cls, type) and issubclass(cls, Effect)):
        raise TypeError(f"register_effect takes an Effect subclass, got {cls!r}")
    if not cls.name or cls.name == Effect.name:
        raise ValueError(f"effect class {cls.__qualname__} must set a name of its own")
    known = _registry.get(cls.name)
    if known is not None and known is not cls:
        raise ValueError(
            f"an effect named {cls.name!r} is registered already ({known.__module__}.{known.__qualname__})"
        )
    _registry[cls.name] = cls
    return cls


def unregister_effect(name: str) -> None:
    """Remove the effect ``name`` from the registry (for tests and interactive sessions)."""
    _registry.pop(name, None)


def load_entry_points() -> None:
    """Register the effects of the entry-point group :data:`ENTRY_POINT_GROUP` not loaded yet."""
    for entry in metadata.entry_points(group=ENTRY_POINT_GROUP):
        if entry.name in _loaded_entry_points:
            continue
        cls = entry.load()
        if not (isinstance(cls, type) and issubclass(cls, Effect)):
            raise TypeError(f"entry point {entry.name} = {entry.value} of {ENTRY_POINT_GROUP} is not an Effect class")
        if cls.name != entry.name:
            raise ValueError(f"entry point {entry.name} of {ENTRY_POINT_GROUP} names an effect called {cls.name!r}")
        register_effect(cls)
        _loaded_entry_points.add(entry.name)


def registered_effects() -> dict[str, type[Effect]]:
    """Every registered effect class by name (shipped, decorated, installed), sorted by name."""
    load_entry_points()
    return dict(sorted(_registry.items()))


def effect_class(name: str, *, source: str | None = None, key: str | None = None) -> type[Effect]:
    """The registered effect class called ``name``; an unknown name is an
    :class:`~shockheat.errors.InputError` naming the known effects and the nearest one.
    ``source``/``key`` say where the name came from (a file, a TOML key)."""
    if name not in _registry:
        load_entry_points()
    try:
        return _registry[name]
    except KeyError:
        known = sorted(_registry)
        nearest = difflib.get_close_matches(str(name), known, n=1)
        hint = f" (did you mean {nearest[0]!r}?)" if nearest else ""
        raise InputError(
            f"unknown effect {name!r}{hint}; known effects: {', '.join(known)}", source=source, key=key or str(name)
        ) from None


def effect_by_name(name: str) -> Effect:
    """A fresh instance of the registered effect called ``name`` (see :func:`effect_class`)."""
    return effect_class(name)()
