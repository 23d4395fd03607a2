"""``rtglint.write``: an Asset as an RTG or AnimRTG file, in its dialect's canonical layout
and the layout trivia it was read with (:mod:`rtglint.asset.layout`).

To a path, the file is written atomically (a temporary file beside it, renamed over it
once complete) and an rtg18 texture table's ``.bin`` beside it the same way; to a binary
stream, the text is streamed and no ``.bin`` is written. An asset that the dialect cannot
hold (animation in rtg18, a texture table in rtg20, names with spaces, ...) is refused
with :class:`WriteError` naming each part, before anything is written.
"""

from __future__ import annotations

import io
import os
from pathlib import Path
from typing import BinaryIO, TextIO

from rtglint.asset.model import Asset
from rtglint.reading.dialect import Dialect, Profile
from rtglint.writing.files import write_asset, write_file
from rtglint.writing.refusals import WriteError


def write(asset: Asset, target: str | os.PathLike[str] | BinaryIO | TextIO, *,
          dialect: Dialect | str | None = None, profile: Profile | str | None = None,
          newline: str | None = None, bin: bool = True, layout: bool = True) -> list[Path]:
    """Write ``asset`` to ``target`` (a path, or a binary stream such as ``sys.stdout.buffer``)
    as ``dialect``/``profile`` (default: the asset's) with ``newline`` ``"lf"`` or
    ``"crlf"`` (default: the asset's, else the layout's: CRLF for Maya). Returns the files
    written (none for a stream). ``bin=False`` leaves an rtg18 ``.bin`` unwritten.
    ``layout=False`` writes the profile's layout only, without the white space the asset
    was read with (which is kept only in its own dialect and profile anyway)."""
    if isinstance(target, (str, os.PathLike)):
        return write_file(asset, target, dialect=dialect, profile=profile, newline=newline, bin=bin,
                          layout=layout)
    stream = target
    if isinstance(stream, io.TextIOBase):
        buffer = getattr(stream, "buffer", None)
        if buffer is None:
            raise TypeError("write to a path or a binary stream (a text stream has no bytes to take)")
        stream.flush()
        stream = buffer
    write_asset(asset, stream, dialect=dialect, profile=profile, newline=newline,  # type: ignore[arg-type]
                layout=layout)
    return []


__all__ = ["write", "WriteError"]
