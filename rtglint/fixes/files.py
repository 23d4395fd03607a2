"""``--fix`` and ``--diff`` over the files of a run: each file with fixes is read again, fixed
(:func:`~rtglint.fixes.passes.fix_bytes`, under the file's own options) and written back
atomically, or only compared (``--diff``). Standard input is never written: its fixed text is
kept for the CLI to print.

A write goes to a temporary file in the file's own folder (so that the rename cannot cross
a file system), flushed to the disk, given the file's permission bits, and renamed over the
file with :func:`os.replace`: a reader sees the old file or the new one, never half of one,
and a failed write leaves the file as it was. A symbolic link is followed: the file it names
is replaced, the link stays.
"""

from __future__ import annotations

import os
import stat
import tempfile
from pathlib import Path

from rtglint.config.options import STDIN_PATH, LintOptions
from rtglint.engine.file import TooLarge, read_limited, read_stdin
from rtglint.fixes.passes import Fixed, fix_bytes, fixes_to_apply
from rtglint.reading.companions import FolderResources
from rtglint.reading.file_bytes import Buffer
from rtglint.results.diagnostics import Diagnostic, FileResult
from rtglint.support.records import record


@record
class FileFix:
    """What ``--fix``/``--diff`` did to one file: how many findings were (or would be) fixed,
    the diff (``--diff``), the fixed text of standard input, the errors a refused fix would
    have added, and why the file could not be read or written (``error``)."""

    path: str
    fixed: int = 0
    diff: str = ""
    data: Buffer | None = None  # standard input's text, fixed or not
    added: tuple[Diagnostic, ...] = ()
    error: str = ""


def write_atomically(path: str, data: Buffer) -> None:
    """Replace the file ``path`` with ``data`` (see the module docstring); OSError when it
    cannot be done, the file then unchanged."""
    target = Path(os.path.realpath(path))
    mode = stat.S_IMODE(os.stat(target).st_mode)
    handle, temporary = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".rtglint-fix",
                                         dir=target.parent)
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
            stream.flush()
            os.fsync(stream.fileno())
        os.chmod(temporary, mode)
        os.replace(temporary, target)
    except BaseException:
        try:
            os.unlink(temporary)
        except OSError:
            pass
        raise


class Fixer:
    """The ``fix`` step of a run (:func:`rtglint.engine.run.lint_paths`): fixes each file that
    has fixes to apply (safe ones; unsafe ones too with ``unsafe``) and writes it, or with
    ``diff`` only makes its diff, and hands back the findings of what is then in the file.
    ``files`` says what was done to each file, in the order they were fixed."""

    def __init__(self, *, unsafe: bool = False, diff: bool = False) -> None:
        self.unsafe = unsafe
        self.diff = diff
        self.files: list[FileFix] = []

    def __call__(self, path: str, options: LintOptions, result: FileResult) -> FileResult:
        stdin = path == STDIN_PATH
        if not fixes_to_apply(result, options, unsafe=self.unsafe):
            if stdin:
                self.files.append(FileFix(path, data=read_stdin()))
            return result
        data: Buffer | str | TooLarge = read_stdin() if stdin else read_limited(path, options.max_file_size)
        if isinstance(data, str | TooLarge):
            reason = data if isinstance(data, str) else "it grew over the size limit"
            self.files.append(FileFix(path, error=f"cannot be read again to fix it: {reason}"))
            return result
        resources = None if stdin else FolderResources(Path(path).parent)
        # the run linted these bytes a moment ago: its result is the first pass's
        fixed = fix_bytes(data, path, options, unsafe=self.unsafe, resources=resources, first=result)
        done = self._done(path, data, fixed, stdin)
        self.files.append(done)
        if fixed.changed and (self.diff or done.error):
            return result  # the file holds what it held
        return fixed.result

    def _done(self, path: str, before: Buffer, fixed: Fixed, stdin: bool) -> FileFix:
        if fixed.refused:
            return FileFix(path, added=fixed.added, data=before if stdin else None)
        if self.diff:
            from rtglint.fixes.diff import unified_diff

            return FileFix(path, fixed.fixed, diff=unified_diff(path, before, fixed.data, fixed.lines))
        if stdin:
            return FileFix(path, fixed.fixed, data=fixed.data)
        if fixed.changed:
            try:
                write_atomically(path, fixed.data)
            except OSError as error:
                return FileFix(path, error=f"cannot be written: {error.strerror or error}")
        return FileFix(path, fixed.fixed)
