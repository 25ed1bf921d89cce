"""Standalone C export of a quarter-car model, for embedding in other programs.

``export_c(model, directory)`` writes the generated functions of the contract (``cpp/README.md``)
as ``{m}.c`` and ``{m}.h``, an example program ``{m}_example.c`` that drives the model with a
fixed-step RK4 over a sinusoidal road and prints the mean heat flux, a ``Makefile`` and a
``README.md`` (from the templates in ``embed/templates``, placeholders ``@NAME@``). The example
embeds the parameter values and rest state it was exported with; ``notes`` (e.g. that an
iterated σdz was embedded as a fixed value) are written into the README. The files are written
to temporary names and renamed together when all are complete.
"""

from __future__ import annotations

import re
import tempfile
from collections.abc import Iterable, Sequence
from importlib import resources
from pathlib import Path

import numpy as np

from ..codegen import contract_functions, identifier, write_sources
from ..errors import InputError
from ..io.output import atomic_files
from ..model import QuarterCar

_PLACEHOLDER = re.compile(r"@([A-Z0-9_]+)@")


def render_template(name: str, values: dict[str, str]) -> str:
    """The template ``embed/templates/{name}`` with every ``@KEY@`` replaced by ``values[KEY]``."""
    text = (resources.files(__package__) / "templates" / name).read_text(encoding="utf-8")
    missing = sorted(set(_PLACEHOLDER.findall(text)) - set(values))
    if missing:
        raise KeyError(f"template {name} needs values for {missing}")
    return _PLACEHOLDER.sub(lambda match: values[match.group(1)], text)


def _c_list(values: Iterable[float]) -> str:
    return ", ".join(repr(float(v)) for v in values)


def _source_texts(model: QuarterCar) -> tuple[str, str]:
    """The model's C source and header (generated in a scratch folder, read back)."""
    with tempfile.TemporaryDirectory(prefix="shockheat-export-") as scratch:
        c_file, h_file = write_sources(model, scratch)
        return c_file.read_text(encoding="ascii"), h_file.read_text(encoding="ascii")


def _readme_notes(notes: Sequence[str]) -> str:
    return "".join(f"\n**Note.** {note}\n" for note in notes)


def _command_note(model: QuarterCar) -> str:
    """The README's sentence on the command inputs (none: an empty line)."""
    if not model.command_inputs:
        return ""
    held = ", ".join(f"{q.name} = {q.default!r} {q.unit}" for q in model.command_inputs)
    return f"The example holds the command inputs at their declared defaults ({held}); feed your signal in `u[2:]`.\n"


def export_c(
    model: QuarterCar, directory: str | Path, p: Sequence[float] | None = None, notes: Sequence[str] = ()
) -> dict[str, Path]:
    """Write the standalone C export of ``model`` into ``directory``; return the files by role.

    ``p`` [SI, manifest order] is embedded in the example program (default: the model's defaults);
    the example starts from the model's rest point for ``p``. ``notes`` are sentences stated in
    the README (what the embedded values assume).
    """
    directory = Path(directory)
    values = np.asarray(model.default_parameters() if p is None else p, dtype=float)
    if values.shape != (len(model.parameters),) or not np.all(np.isfinite(values)):
        raise InputError(f"p must hold {len(model.parameters)} finite values (the model's parameters)", key="p")
    m = identifier(model)
    functions = contract_functions(model, m)
    rhs, derived = functions["rhs"], functions["derived"]
    fields = {
        "M": m, "NX": str(len(model.states)), "NP": str(len(values)), "ND": str(derived.size1_out(0)),
        "P": _c_list(values), "X0": _c_list(model.rest_point(values)),
        "SZ_ARG": str(max(rhs.sz_arg(), derived.sz_arg(), 5)), "SZ_RES": str(max(rhs.sz_res(), derived.sz_res(), 1)),
        "SZ_IW": str(max(rhs.sz_iw(), derived.sz_iw(), 1)), "SZ_W": str(max(rhs.sz_w(), derived.sz_w(), 1)),
        "I_A": str(model.state_names.index("A")), "I_Z2": str(model.state_names.index("z2")),
        "DESCRIPTION": repr(model),
        "STATES": ", ".join(q.label for q in model.states),
        "NU": str(len(model.inputs)), "INPUTS": ", ".join(q.label for q in model.inputs),
        "COMMANDS": "".join(f", {q.default!r}" for q in model.command_inputs),
        "COMMAND_NOTE": _command_note(model),
        "PARAMETERS": ", ".join(q.label for q in model.parameters),
        "NOTES": _readme_notes(notes),
    }  # fmt: skip
    source, header = _source_texts(model)
    texts = {
        "source": (directory / f"{m}.c", source, "ascii"),
        "header": (directory / f"{m}.h", header, "ascii"),
        "example": (directory / f"{m}_example.c", render_template("example.c", fields), "ascii"),
        "makefile": (directory / "Makefile", render_template("Makefile", fields), "ascii"),
        "readme": (directory / "README.md", render_template("README.md", fields), "utf-8"),
    }
    with atomic_files(*(path for path, _, _ in texts.values())) as temporaries:
        for temporary, (_, text, encoding) in zip(temporaries, texts.values()):
            temporary.write_text(text, encoding=encoding)
    return {role: path for role, (path, _, _) in texts.items()}
