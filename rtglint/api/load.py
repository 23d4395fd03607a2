"""``rtglint.load`` and ``rtglint.loads``: a file (or its bytes) as an :class:`Asset`, with
the linter's findings on it.

The file is read once: the linter's own pass over it (:func:`rtglint.engine.file.lint_document`,
every rule, every value float64) gives both the findings and the document the asset is
built from, so ``asset.diagnostics`` are exactly what ``rtglint check`` reports for the
file (with the default configuration). With ``strict`` (the default), a file whose errors
make its content unreliable (:data:`rtglint.asset.errors.UNRELIABLE_CODES`: input and
syntax errors, indices out of range, ...) raises :class:`LoadError` carrying those
findings; otherwise the asset holds what could be read. A file of which nothing can be
read (missing, binary, of no dialect, too large) raises even when not strict.
"""

from __future__ import annotations

import os

from rtglint.asset.build import asset_of
from rtglint.asset.errors import LoadError, unreliable
from rtglint.asset.model import Asset
from rtglint.config.options import LintOptions
from rtglint.reading.dialect import Dialect, Profile
from rtglint.results.diagnostics import FileResult

BYTES_PATH = "<bytes>"


def _options(dialect: Dialect | str | None, profile: Profile | str | None) -> LintOptions:
    chosen = Dialect(dialect) if dialect is not None else None
    kind = Profile(profile) if profile is not None else None
    if kind is not None and chosen is not None and chosen is not Dialect.RTG20:
        raise ValueError(f"profile {kind.value} applies to rtg20 only, not {chosen.value}")
    return LintOptions(dialect=chosen, profile=kind)


def load(path: str | os.PathLike[str], *, dialect: Dialect | str | None = None,
         profile: Profile | str | None = None, strict: bool = True) -> Asset:
    """Read the RTG or AnimRTG file at ``path`` (dialect and profile detected unless given).

    Raises :class:`LoadError` when nothing can be read, and, with ``strict``, when the
    file's errors make its content unreliable; ``asset.diagnostics`` holds every finding."""
    from rtglint.engine.file import lint_file_document

    name = os.fspath(path)
    result, document = lint_file_document(name, _options(dialect, profile))
    return _asset(result, document, name, name, strict)


def loads(data: bytes | bytearray | memoryview | str, *, dialect: Dialect | str | None = None,
          profile: Profile | str | None = None, strict: bool = True) -> Asset:
    """:func:`load` for a file's content. Text is taken as the file's characters, one
    byte each (latin-1), as a file is read. Without a file there is no folder, so the
    ``.bin`` of an rtg18 texture table is not looked at (as for standard input)."""
    from rtglint.engine.file import lint_document

    raw = _bytes(data)
    result, document = lint_document(raw, BYTES_PATH, _options(dialect, profile))
    return _asset(result, document, BYTES_PATH, None, strict)


def _bytes(data: bytes | bytearray | memoryview | str) -> bytes:
    if isinstance(data, str):
        try:
            return data.encode("latin-1")
        except UnicodeEncodeError:
            return data.encode("utf-8")
    return bytes(data)


def _asset(result: FileResult, document: object, name: str, path: str | None, strict: bool) -> Asset:
    diagnostics = result.diagnostics
    if document is None:
        why = [d for d in diagnostics if d.severity.value == "error"] or list(diagnostics)
        if why:
            raise LoadError.of(name, diagnostics, why)
        raise LoadError(f"{name}: nothing could be read", diagnostics, name)
    if strict:
        why = unreliable(diagnostics)
        if why:
            raise LoadError.of(name, diagnostics, why)
    from rtglint.model.document import Document

    assert isinstance(document, Document)
    asset = asset_of(document, path, diagnostics)
    from rtglint.writing.trivia import read_layout

    read_layout(asset, document)
    return asset
