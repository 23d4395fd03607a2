"""``rtglint write INPUT -o FILE``: a dump (``rtglint dump``'s JSON) or an RTG/AnimRTG file
written as an RTG file in the canonical layout of a dialect and profile, with the layout
trivia the input was read with (an RTG file, or a dump made with ``--layout``) unless
``--canonical``.

Exit codes: 0 written; 2 usage errors, an input that is not a dump or a readable file, or
an asset the asked dialect cannot hold: one line on stderr, never a traceback, and
nothing written (the output is written to a temporary file and renamed once complete).
"""

import sys
from enum import StrEnum
from typing import Annotated

import typer

from rtglint.cli.app import app, usage_error
from rtglint.reading.dialect import Dialect, Profile


class Newline(StrEnum):
    LF = "lf"
    CRLF = "crlf"


def _is_dump(data: bytes) -> bool:
    return data.lstrip()[:1] == b"{"


@app.command("write")
def write_command(
    source: Annotated[str, typer.Argument(metavar="INPUT", help="A JSON dump (rtglint dump), an RTG or AnimRTG "
                                          "file, or - for standard input.", show_default=False)],
    output: Annotated[str, typer.Option("--output", "-o", metavar="FILE", help="The file to write (- for "
                                        "standard output).", show_default=False)],
    dialect: Annotated[Dialect | None, typer.Option("--dialect", case_sensitive=False,
                                                    help="Write as this dialect (default: the input's).",
                                                    show_default=False)] = None,
    profile: Annotated[Profile | None, typer.Option("--profile", case_sensitive=False,
                                                    help="Write in this rtg20 exporter's layout (default: "
                                                    "the input's).", show_default=False)] = None,
    newline: Annotated[Newline | None, typer.Option("--newline", case_sensitive=False,
                                                    help="Line ends (default: the input's, else the "
                                                    "layout's: CRLF for Maya, LF otherwise).",
                                                    show_default=False)] = None,
    no_bin: Annotated[bool, typer.Option("--no-bin", help="Do not write the .bin of an rtg18 texture "
                                         "table.")] = False,
    canonical: Annotated[bool, typer.Option("--canonical", help="Write the layout's own white space, not "
                                            "the indents and blank lines the input was read with.")] = False,
) -> None:
    """Write a dump or a file as an RTG file, its white space as read unless --canonical."""
    from rtglint.api.dump import load_dump
    from rtglint.api.load import load, loads
    from rtglint.api.write import write
    from rtglint.asset.errors import LoadError
    from rtglint.writing.refusals import WriteError

    if profile is not None and dialect is not None and dialect is not Dialect.RTG20:
        usage_error(f"--profile {profile.value} applies to rtg20 only, but --dialect is {dialect.value}")
    try:
        data = sys.stdin.buffer.read() if source == "-" else _head(source)
        if _is_dump(data):
            asset = load_dump(data if source == "-" else source)
        else:
            asset = loads(data) if source == "-" else load(source)
        if output == "-":
            write(asset, sys.stdout.buffer, dialect=dialect, profile=profile,
                  newline=newline.value if newline else None, layout=not canonical)
            sys.stdout.flush()
        else:
            write(asset, output, dialect=dialect, profile=profile,
                  newline=newline.value if newline else None, bin=not no_bin, layout=not canonical)
    except (LoadError, WriteError) as error:
        usage_error(str(error))
    except OSError as error:
        usage_error(f"cannot write {output}: {error.strerror or error}")


def _head(path: str) -> bytes:
    """The first bytes of ``path`` (to tell a dump from an RTG file); nothing when it cannot
    be read (the loader then says why)."""
    try:
        with open(path, "rb") as handle:
            return handle.read(4096)
    except OSError:
        return b""
