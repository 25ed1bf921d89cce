"""Model loading for the core: built into the extension, or compiled at run time and loaded.

Nothing here knows a force law: it hands the C++ core a model made by
:class:`~shockheat.model.QuarterCar` through the generated code of :mod:`shockheat.codegen`.
"""

from __future__ import annotations

import json
import threading
import warnings
from collections import OrderedDict
from collections.abc import Hashable
from types import ModuleType
from typing import Any

from ..codegen import compile_model, content_hash, identifier
from ..model import QuarterCar

_models: dict[str, Any] = {}
_models_lock = threading.Lock()

#: How many model structures :func:`shared_model` keeps (least recently used dropped first).
SHARED_MODELS = 64
_shared: OrderedDict[Hashable, QuarterCar] = OrderedDict()


def _part_key(part: object) -> Hashable | None:
    """What identifies an element's or effect's equations: its type, ``key()`` and attributes;
    ``None`` for an instance whose attributes are not hashable (it is never shared: an ``id()``
    would be reused by another object once this one is collected)."""
    attributes = vars(part) if hasattr(part, "__dict__") else {}
    try:
        state = tuple(sorted(attributes.items()))
        hash(state)
    except TypeError:
        return None
    return (type(part), part.key(), state)  # type: ignore[attr-defined]  # Element and Effect have key()


def shared_model(model: QuarterCar) -> QuarterCar:
    """The process's one :class:`QuarterCar` of ``model``'s structure (the first such model
    asked for), so its equations, content hash, rest-point functions and compiled handle are built
    once however many scenarios ask for the same vehicle.

    Two models share a structure when their elements and effects are of the same types with the
    same ``key()`` and attributes; a model with an element or effect whose attributes are not
    hashable is returned as it is. The cache keeps the :data:`SHARED_MODELS` most recently used structures.
    """
    key = tuple(_part_key(part) for part in (*model.elements, *model.effects))
    if None in key:
        return model
    with _models_lock:
        shared = _shared.get(key)
        if shared is None:
            _shared[key] = shared = model
            while len(_shared) > SHARED_MODELS:
                _shared.popitem(last=False)
        else:
            _shared.move_to_end(key)
        return shared


def core_module() -> ModuleType:
    """The compiled core ``shockheat._core``; an ImportError saying how to build it if missing."""
    try:
        from .. import _core
    except ImportError as err:  # pragma: no cover - only without a built extension
        raise ImportError(
            "shockheat._core, the compiled simulation core, is not built; install the package "
            "(pip install .) or run 'make test' / 'make demo'"
        ) from err
    return _core


def load_core_model(model: QuarterCar) -> Any:
    """The core's handle (``shockheat._core.Model``) of ``model``: built into the extension if it
    is a base variant whose generated code matches these equations, else compiled once into the
    cache and loaded."""
    key = content_hash(model)
    with _models_lock:
        cached = _models.get(key)
        if cached is not None:
            return cached
        core = core_module()
        name = identifier(model)
        handle = None
        if name in core.builtin_model_names():
            handle = core.builtin_model(name)
            if json.loads(handle.manifest)["hash"] != key:
                warnings.warn(
                    f"the built-in model {name} was generated from other equations than "
                    "this source tree's (rebuild the extension); compiling it at run time instead",
                    RuntimeWarning,
                    stacklevel=2,
                )
                handle = None
        if handle is None:
            library = compile_model(model)
            handle = core.load_model(str(library), name)
            if json.loads(handle.manifest)["hash"] != key:
                raise RuntimeError(f"the compiled model {library} does not match its equations (stale cache?)")
        _models[key] = handle
        return handle
