"""Where a written asset goes: a binary stream, or a path, atomically, with its ``.bin``.

:func:`write_asset` checks that the asset can be written as asked
(:mod:`rtglint.writing.refusals`) before it writes a byte, then streams it in its
dialect's canonical layout, with the layout trivia its sections keep
(:mod:`rtglint.asset.layout`) when it is written in its own dialect and profile.
:func:`write_file` writes to a temporary file in the target's folder and renames it over
the target once complete (``os.replace``), so a failure leaves nothing half-written and
the old file, if any, as it was; an rtg18 asset with a texture table gets its ``.bin``
beside it the same way (the header and each entry's pixels, as :meth:`Asset.pixels` gives
them), unless ``bin`` is False.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import BinaryIO

from rtglint.asset.model import CRLF, LF, Asset
from rtglint.reading.dialect import Dialect, Profile
from rtglint.writing.refusals import WriteError, check_writable

NEWLINES = {"lf": LF, "crlf": CRLF, LF: LF, CRLF: CRLF}


def resolve(asset: Asset, dialect: Dialect | str | None, profile: Profile | str | None) -> tuple[Dialect, Profile | None]:
    """The dialect and profile to write: as asked, else the asset's."""
    chosen = Dialect(dialect) if dialect is not None else Dialect(asset.dialect)
    if chosen is not Dialect.RTG20:
        if profile is not None:
            raise WriteError(f"profile {Profile(profile).value} applies to rtg20 only, not {chosen.value}")
        return chosen, None
    if profile is not None:
        return chosen, Profile(profile)
    if asset.profile is not None and Dialect(asset.dialect) is Dialect.RTG20:
        return chosen, Profile(asset.profile)
    return chosen, Profile.POWERANIMATOR


def newline_of(asset: Asset, dialect: Dialect, profile: Profile | None, newline: str | None) -> str:
    """The line end to write: as asked (``lf``/``crlf``), else the asset's, else the layout's."""
    if newline is not None:
        if newline not in NEWLINES:
            raise WriteError(f"newline must be lf or crlf, not {newline!r}")
        return NEWLINES[newline]
    if asset.newline is not None and asset.newline in NEWLINES and (
            Dialect(asset.dialect) is dialect and asset.profile == profile):
        return NEWLINES[asset.newline]
    if dialect is Dialect.ANIMRTG:
        return LF
    from rtglint.writing.layouts import layout_for

    return layout_for(dialect, profile).newline


def write_asset(asset: Asset, stream: BinaryIO, *, dialect: Dialect | str | None = None,
                profile: Profile | str | None = None, newline: str | None = None, layout: bool = True) -> None:
    """Write ``asset`` to a binary ``stream`` (checked first: nothing is written when a part
    cannot be), with the layout trivia of its sections unless ``layout`` is False. The
    ``.bin`` of a texture table is not written (see :func:`write_bin`)."""
    chosen, kind = resolve(asset, dialect, profile)
    check_writable(asset, chosen)
    end = newline_of(asset, chosen, kind, newline)
    if chosen is Dialect.ANIMRTG:
        from rtglint.writing.animrtg import write_stream

        assert asset.stream is not None
        write_stream(asset.stream, stream.write, end)
        return
    from rtglint.writing.document import write_document
    from rtglint.writing.layouts import layout_for

    write_document(asset, stream.write, layout_for(chosen, kind), end, keep=layout)


def bin_bytes(asset: Asset) -> Iterator[bytes]:
    """The ``.bin`` of the asset's texture table: its header, then each entry's pixels as
    stored (rows from the bottom). Raises :class:`WriteError` when an entry's pixels
    cannot be had."""
    from rtglint.asset.pixels import image_to_stored
    from rtglint.writing.document import bin_header

    table = asset.texture_table
    assert table is not None
    yield bin_header(asset)
    for k, entry in enumerate(table.entries):
        try:
            image = asset.pixels(k)
        except LookupError as error:
            raise WriteError(f"texture entry {k} ({entry.shader}): no pixels to write: {error}") from None
        data = image_to_stored(image)
        if entry.byte_size is not None and entry.byte_size != len(data):
            raise WriteError(f"texture entry {k} ({entry.shader}) declares {entry.byte_size} bytes but its "
                             f"{entry.width}x{entry.height} pixels are {len(data)}")
        yield data


@contextmanager
def _replacing(target: Path) -> Iterator[BinaryIO]:
    """A temporary file beside ``target`` that replaces it when the block ends without an
    error, and is removed when it does not."""
    folder = target.parent if str(target.parent) else Path(".")
    handle = tempfile.NamedTemporaryFile("wb", dir=folder, prefix=f".{target.name}.", suffix=".tmp", delete=False)
    try:
        with handle:
            yield handle  # type: ignore[misc]
        mode = os.stat(target).st_mode & 0o7777 if target.exists() else 0o666 & ~_umask()
        os.chmod(handle.name, mode)
        os.replace(handle.name, target)
    except BaseException:
        try:
            os.unlink(handle.name)
        except OSError:
            pass
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_file(asset: Asset, path: str | os.PathLike[str], *, dialect: Dialect | str | None = None,
               profile: Profile | str | None = None, newline: str | None = None, bin: bool = True,
               layout: bool = True) -> list[Path]:
    """Write ``asset`` to ``path`` atomically (and, for an rtg18 texture table, its ``.bin``
    beside it, named as the table says); returns the files written."""
    target = Path(path)
    chosen, kind = resolve(asset, dialect, profile)
    check_writable(asset, chosen)
    written = [target]
    table = asset.texture_table if chosen is Dialect.RTG18 else None
    parts: list[bytes] = []
    if table is not None and bin:
        parts = list(bin_bytes(asset))  # every pixel had before anything is written
        from rtglint.reading.companions import FolderResources

        resolved, why = FolderResources(target.parent).resolve(table.bin_name)
        if resolved is None:
            raise WriteError(f"the texture table's .bin {table.bin_name!r} cannot be written beside "
                             f"{target.name}: {why}")
    with _replacing(target) as handle:
        write_asset(asset, handle, dialect=chosen, profile=kind, newline=newline, layout=layout)
    if parts and table is not None:
        bin_path = target.parent / table.bin_name
        with _replacing(bin_path) as handle:
            for part in parts:
                handle.write(part)
        written.append(bin_path)
    return written
