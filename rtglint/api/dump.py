"""``rtglint.dump``, ``rtglint.dumps`` and ``rtglint.load_dump``: an Asset as JSON
(``schemas/document.schema.json``) and back (:mod:`rtglint.asset.dump`)."""

from __future__ import annotations

import os
from typing import Any

from rtglint.asset import dump as documents
from rtglint.asset.errors import LoadError
from rtglint.asset.model import Asset


def dump(asset: Asset, *, arrays: bool = True, spans: bool = False, layout: bool = False) -> dict[str, Any]:
    """The asset as a JSON-ready dict: everything it holds (``arrays=False`` leaves the
    bulk arrays out, keeping their counts; ``spans=True`` adds where each element is in
    the file; ``layout=True`` the white space its lines were read with where it is not
    the profile's, so that :func:`load_dump` gives an asset that writes the file back
    byte for byte), described by ``schemas/document.schema.json``."""
    return documents.dump(asset, arrays=arrays, spans=spans, layout=layout)


def dumps(asset: Asset, *, arrays: bool = True, spans: bool = False, layout: bool = False,
          indent: int | None = None) -> str:
    """:func:`dump` as JSON text (compact unless ``indent`` is given), ending with a newline."""
    return documents.dumps(asset, arrays=arrays, spans=spans, layout=layout, indent=indent)


def load_dump(source: dict[str, Any] | str | bytes | os.PathLike[str]) -> Asset:
    """The asset a dump holds: the dict :func:`dump` made, its JSON text (or bytes), or the
    path of a JSON file. Raises :class:`~rtglint.asset.errors.LoadError` with a message
    naming the place for anything that is not such a dump (or a dump without arrays)."""
    if isinstance(source, dict):
        return documents.load_dump(source)
    if isinstance(source, (bytes, bytearray)):
        return documents.load_dump(bytes(source))
    if isinstance(source, str) and source.lstrip().startswith("{"):
        return documents.load_dump(source)
    name = os.fspath(source)
    try:
        with open(name, "rb") as handle:
            text = handle.read()
    except OSError as error:
        raise LoadError(f"{name}: cannot be read: {error.strerror or error}", path=name) from None
    return documents.load_dump(text, name=name)
