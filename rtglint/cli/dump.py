"""``rtglint dump FILE``: the file as JSON (``schemas/document.schema.json``).

Exit codes: 0 the dump was written; 2 usage errors, and an input that cannot be read or
(unless ``--lenient``) whose errors make its content unreliable: one line on stderr,
never a traceback.
"""

import sys
from typing import Annotated

import typer

from rtglint.cli.app import PROG, USAGE_EXIT, app, usage_error
from rtglint.reading.dialect import Dialect, Profile


@app.command("dump")
def dump_command(
    path: Annotated[str, typer.Argument(metavar="FILE", help="An RTG or AnimRTG file, or - for standard input.",
                                        show_default=False)],
    output: Annotated[str | None, typer.Option("--output", "-o", metavar="OUT",
                                               help="Write the JSON to OUT instead of standard output.",
                                               show_default=False)] = None,
    no_arrays: Annotated[bool, typer.Option("--no-arrays", help="Leave out the bulk arrays (rows, "
                                            "indices, pixels); their counts stay.")] = False,
    spans: Annotated[bool, typer.Option("--spans", help="Say where each element is in the file "
                                        "(lines and columns).")] = False,
    layout: Annotated[bool, typer.Option("--layout", help="Keep the indents, gaps and blank lines the "
                                         "file's lines have where its profile would write others, "
                                         "so that rtglint write gives the file back byte for byte.")] = False,
    indent: Annotated[int | None, typer.Option("--indent", metavar="N", min=0,
                                               help="Indent the JSON by N spaces (default: compact).",
                                               show_default=False)] = None,
    dialect: Annotated[Dialect | None, typer.Option("--dialect", case_sensitive=False,
                                                    help="Read as this dialect instead of detecting it.",
                                                    show_default=False)] = None,
    profile: Annotated[Profile | None, typer.Option("--profile", case_sensitive=False,
                                                    help="Exporter profile of an rtg20 file instead of detecting it.",
                                                    show_default=False)] = None,
    lenient: Annotated[bool, typer.Option("--lenient", help="Dump what can be read of a file whose "
                                          "errors make its content unreliable.")] = False,
) -> None:
    """Write an RTG or AnimRTG file as JSON: its header, flags, materials, hierarchy, objects
    (rows and polygons), texture table, animation or stream, and the linter's findings."""
    from rtglint.api.dump import dumps
    from rtglint.api.load import load, loads
    from rtglint.asset.errors import LoadError

    if profile is not None and dialect is not None and dialect is not Dialect.RTG20:
        usage_error(f"--profile {profile.value} applies to rtg20 only, but --dialect is {dialect.value}")
    try:
        if path == "-":
            asset = loads(sys.stdin.buffer.read(), dialect=dialect, profile=profile, strict=not lenient)
        else:
            asset = load(path, dialect=dialect, profile=profile, strict=not lenient)
    except LoadError as error:
        usage_error(f"{error} (--lenient dumps what can be read)" if error.diagnostics and not lenient
                    and _readable(error) else str(error))
    text = dumps(asset, arrays=not no_arrays, spans=spans, layout=layout, indent=indent)
    if output is None or output == "-":
        sys.stdout.write(text)
        sys.stdout.flush()
        return
    try:
        with open(output, "w", encoding="utf-8", newline="\n") as handle:
            handle.write(text)
    except OSError as error:
        typer.echo(f"{PROG}: error: cannot write {output}: {error.strerror or error}", err=True)
        raise typer.Exit(USAGE_EXIT) from None


def _readable(error: "object") -> bool:
    """Whether the file parsed (its errors are of content, not of reading)."""
    codes = {d.code for d in getattr(error, "diagnostics", ())}
    return not codes & {"RTG001", "RTG002", "RTG004", "RTG006"}
