"""The process entry point: ``rtglint`` (the console script) and ``python -m rtglint``.

It imports every command module (each registers itself on :data:`rtglint.cli.app.app`, in
the order ``--help`` lists them), routes a bare ``rtglint PATH...`` to ``check`` and ends
the process with the command's status.
"""

import os
import sys
from collections.abc import Sequence
from typing import NoReturn

from rtglint.cli import check, dump, export, preview, rules, server, textures, write  # noqa: F401  (they register their commands)
from rtglint.cli.app import PROG, app
from rtglint.cli.check import CHECK_VALUE_OPTIONS

COMMANDS = frozenset({"check", "rules", "explain", "dump", "write", "export", "textures", "preview", "server"})
ROOT_OPTIONS = frozenset({"--version", "--help", "-h", "--install-completion", "--show-completion"})


def route(argv: Sequence[str]) -> list[str]:
    """Insert ``check`` unless the first argument that is neither an option nor an option's
    value is a command: ``rtglint a.rtg`` is ``rtglint check a.rtg``, and so is
    ``rtglint --format json`` (which then asks for a path). ``--version`` and ``--help``
    before any path keep their global meaning; no arguments at all print the help."""
    args = list(argv)
    index = 0
    while index < len(args):
        arg = args[index]
        if arg in ROOT_OPTIONS:
            return args
        if arg == "--":
            return ["check", *args]
        if arg == "-" or not arg.startswith("-"):
            return args if arg in COMMANDS else ["check", *args]
        index += 2 if arg in CHECK_VALUE_OPTIONS else 1
    return ["check", *args] if args else args


def main(argv: Sequence[str] | None = None) -> None:
    """Run the command line on ``argv`` (default: ``sys.argv[1:]``); exits with its status."""
    args = sys.argv[1:] if argv is None else list(argv)
    app(args=route(args), prog_name=PROG)


def run() -> None:
    """The ``rtglint`` console script and ``python -m rtglint``: :func:`main` in a process
    that ends with it. Four settings only a whole process may choose (none changes the
    output or the exit status), and so not made in :func:`main`, which a program may call
    and then go on:

    * ``OPENBLAS_NUM_THREADS=1`` unless the environment says otherwise: the BLAS of the
      numpy wheels (OpenBLAS) starts a pool of threads when numpy is imported, which spin
      on the other cores and are stopped again at exit. rtglint's only BLAS work is 4x4
      matrix products, and a parallel run uses processes (``--jobs``; the workers inherit
      the setting), so one thread is enough.
    * A first collector generation of 100,000 objects instead of 700: importing numpy,
      lark, typer and the rules allocates some 50,000 objects, and the default threshold
      runs the cyclic collector about 80 times over them (mypy raises it for the same
      reason). Linting creates few cycles; peak memory is the same.
    * The heap keeps what a file's temporaries freed, for the next file's
      (:func:`rtglint.reading.file_bytes.keep_freed_heap`): by default glibc maps every
      block of more than 128 KiB afresh, a page fault for each of its pages: 120 corpus
      exports, 25,910 faults by default and 8,445 so.
    * No tear-down of the interpreter at the end (:func:`_end`): the exit functions run and
      the output is flushed, then the process ends. Freeing every module and array one by
      one took 8 ms after a 5 KB file and about 40 ms after the 1M-polygon one; the system
      takes the memory back at once.
    """
    import gc

    from rtglint.reading.file_bytes import keep_freed_heap

    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    gc.set_threshold(100_000, *gc.get_threshold()[1:])
    keep_freed_heap()
    try:
        main()
    except SystemExit as done:
        _end(done.code)
    _end(0)  # pragma: no cover - main ends with SystemExit


def _end(code: object) -> NoReturn:
    """End the process with the status ``code`` means to :class:`SystemExit`, as the
    interpreter would but without tearing it down: exit functions (:mod:`atexit`) run, the
    standard streams are flushed, and then :func:`os._exit`."""
    import atexit

    if code is None:
        status = 0
    elif isinstance(code, int):
        status = code
    else:
        print(code, file=sys.stderr)
        status = 1
    atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        if stream.closed:  # closed by its owner (the language server's exit): nothing is left in it
            continue
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe: what is left is lost
            status = status or 1
    os._exit(status)
