"""Embedding a model in other programs: the standalone C export."""

from .export import export_c

__all__ = ["export_c"]
