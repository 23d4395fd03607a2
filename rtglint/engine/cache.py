"""The result cache: a file whose bytes, configuration and companion files have not changed
is not linted again.

One entry per (path, effective configuration), in ``<cache dir>/results/ab/cdef…``:

* the entry's **name** is a hash of the cache format, rtglint's version, a fingerprint of
  the code that computes results (every ``.py`` file of the package and the grammar files,
  so an edited rule never serves a stale result in development; the installed lark and
  numpy; the Python version), the options that decide a file's result (dialect, profile,
  the codes the selection enables, severity overrides, ``max_file_size``, ``debug`` — not
  the baseline or ``max_per_rule``, which are applied to the result afterwards) and the
  path as given;
* its **content** is a version header, then a pickle of the digest of the bytes that were
  linted, the companion-file questions the rules asked with their answers
  (:mod:`rtglint.reading.companions`), and the :class:`~rtglint.results.diagnostics.FileResult`.

An entry is served only when the file's bytes have the same digest and every companion
question gets the same answer again; otherwise the file is linted and the entry replaced.
Keying on the path keeps one entry per file however often it is edited. Entries are
written to a temporary file in the entry's folder, then renamed over the old one
(``os.replace``), so a reader sees an old entry or a new one, never half of one. An entry
that cannot be read, is truncated, has another header or does not unpickle into exactly
the classes a result is made of (a restricted unpickler: nothing else is ever constructed)
is ignored and the file linted. Nothing that is not kept (standard input, unreadable or
too large files, internal errors) is ever looked up.

The cache folder holds a ``CACHEDIR.TAG`` (backup tools skip it) and a ``.gitignore`` of
``*``. Old entries are not pruned: delete the folder at will.
"""

from __future__ import annotations

import hashlib
import io
import os
import pickle
import sys
import tempfile
from collections.abc import Sequence
from dataclasses import fields
from enum import Enum
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING

from rtglint.config.options import STDIN_PATH, LintOptions
from rtglint.engine.file import Linted, TooLarge, content_digest, read_limited
from rtglint.reading.companions import Consulted, still_answered
from rtglint.results.diagnostics import FileResult
from rtglint.support.package_data import grammar_dir

if TYPE_CHECKING:
    from rtglint.rules.selection import Selection

CACHE_FORMAT = 1
HEADER = b"rtglint result cache %d\n" % CACHE_FORMAT
ENTRIES = "results"
APPLIED_AFTER = frozenset({"baseline", "max_per_rule"})  # LintOptions fields a result ignores
DEPENDENCIES = ("lark", "numpy")
LOOKUP_CHUNK = 32  # lookups per thread task
CACHEDIR_TAG = (
    "Signature: 8a477f597d28d172789f06886806bc55\n"
    "# This file is a cache directory tag created by rtglint.\n"
    "# For information about cache directory tags, see https://bford.info/cachedir/\n"
)
GITIGNORE = "# Automatically created by rtglint.\n*\n"

# What an entry may construct when it is read: the classes a result is made of, nothing else.
_RESULT_CLASSES = frozenset({
    ("rtglint.results.diagnostics", "FileResult"),
    ("rtglint.results.diagnostics", "Diagnostic"),
    ("rtglint.rules.registry", "Severity"),
    ("rtglint.reading.source", "Span"),
    ("rtglint.reading.findings", "Related"),
    ("rtglint.reading.findings", "Fix"),
    ("rtglint.reading.findings", "Edit"),
    ("rtglint.reading.findings", "Applicability"),
    ("rtglint.rules.animation", "StreamSummary"),
    ("rtglint.rules.animation", "FrameRange"),
})


# --- what decides a result ---------------------------------------------------------------


@cache
def code_fingerprint() -> str:
    """A hash of everything that computes a result besides the options: rtglint's source
    and grammar files, the installed lark and numpy, the Python version."""
    import importlib.util

    import rtglint

    digest = hashlib.blake2b(digest_size=32)
    digest.update(sys.version.encode())
    package = Path(rtglint.__file__).parent
    sources = sorted(package.rglob("*.py"))
    folder = grammar_dir()
    sources += sorted(folder.glob("*.lark")) if folder.is_dir() else []
    for name in DEPENDENCIES:
        spec = importlib.util.find_spec(name)
        if spec is not None and spec.origin:
            origin = Path(spec.origin)  # its __init__.py, and version.py where it has one
            sources += [path for path in (origin, origin.with_name("version.py")) if path.is_file()]
    for source in sources:
        digest.update(str(source).encode() + b"\0")
        try:
            digest.update(source.read_bytes())
        except OSError:
            digest.update(b"\0unreadable")
        digest.update(b"\0")
    return digest.hexdigest()


@cache
def _enabled_codes(selection: Selection) -> tuple[str, ...] | str:
    """The codes ``selection`` enables; ``"all"`` for the empty selection, which enables every
    code whatever the registry holds (and the code fingerprint changes with the registry):
    saying so needs no rule module, so a run whose results all come from the cache never
    imports the rules, the document model or numpy."""
    if not selection.select and not selection.ignore:
        return "all"
    from rtglint.rules.registry import all_rules

    return tuple(rule.code for rule in all_rules() if selection.enabled(rule))


def options_key(options: LintOptions) -> str:
    """The options that decide a file's result, canonically: the selection as the codes it
    enables, severity overrides sorted. A field added to LintOptions is part of the key
    unless it is listed in :data:`APPLIED_AFTER`."""
    parts: list[tuple[str, object]] = []
    for item in fields(options):
        if item.name in APPLIED_AFTER:
            continue
        value = getattr(options, item.name)
        if item.name == "selection":
            value = _enabled_codes(value)
        elif item.name == "severity":
            value = tuple(sorted((code, str(severity)) for code, severity in value.items()))
        elif isinstance(value, Enum):
            value = value.value
        parts.append((item.name, value))
    return repr(parts)


# --- entries -----------------------------------------------------------------------------


class _ResultUnpickler(pickle.Unpickler):
    def find_class(self, module: str, name: str) -> type:
        if (module, name) not in _RESULT_CLASSES:
            raise pickle.UnpicklingError(f"{module}.{name} is not part of a result")
        return super().find_class(module, name)


def _decode_entry(raw: bytes) -> tuple[bytes, Consulted, FileResult] | None:
    if not raw.startswith(HEADER):
        return None
    try:
        loaded = _ResultUnpickler(io.BytesIO(raw[len(HEADER):])).load()
    except Exception:  # a truncated or foreign entry: ignored, the file is linted
        return None
    if not (isinstance(loaded, tuple) and len(loaded) == 3):
        return None
    digest, consulted, result = loaded
    if not (isinstance(digest, bytes) and isinstance(consulted, tuple) and isinstance(result, FileResult)):
        return None
    return digest, consulted, result


class ResultCache:
    """The cache in ``directory`` (created when the first entry is written)."""

    def __init__(self, directory: str | os.PathLike[str]) -> None:
        self.directory = Path(directory)
        self.hits = 0
        self.writes = 0
        self.write_error: str | None = None  # why the last write failed, if one did
        self._prepared = False

    def _entry(self, path: str, options: LintOptions) -> Path:
        import rtglint

        key = repr((CACHE_FORMAT, rtglint.__version__, code_fingerprint(), options_key(options), path))
        name = hashlib.blake2b(key.encode("utf-8", "surrogateescape"), digest_size=20).hexdigest()
        return self.directory / ENTRIES / name[:2] / name[2:]

    def get(self, path: str, options: LintOptions) -> FileResult | None:
        """The kept result of ``path`` when its bytes and companion answers are unchanged."""
        if path == STDIN_PATH:
            return None
        return self._lookup(self._entry(path, options), path, options.max_file_size)

    def _lookup(self, entry: Path, path: str, limit: int) -> FileResult | None:
        try:
            raw = entry.read_bytes()
        except (OSError, ValueError):
            return None
        decoded = _decode_entry(raw)
        if decoded is None:
            return None
        digest, consulted, result = decoded
        content = read_limited(path, limit)
        if isinstance(content, str | TooLarge):  # unreadable or too large now: lint it again
            return None
        if content_digest(content) != digest or result.path != path:
            return None
        try:
            if not still_answered(Path(path).parent, consulted):
                return None
        except Exception:  # a question this version cannot ask again: lint the file
            return None
        return result

    def get_all(self, tasks: Sequence[tuple[str, LintOptions]], threads: int = 1) -> list[FileResult | None]:
        """:meth:`get` for every task, in order; files are read and hashed in ``threads``
        threads (hashing releases the GIL). The entries' names are computed first, here:
        they need the registry, which is not loaded by two threads at once."""
        lookups = [(self._entry(path, options), path, options.max_file_size)
                   for path, options in tasks if path != STDIN_PATH]
        if threads <= 1 or len(lookups) < 2 * threads:
            hits = [self._lookup(*lookup) for lookup in lookups]
        else:
            from concurrent.futures import ThreadPoolExecutor

            def look_up(chunk: Sequence[tuple[Path, str, int]]) -> list[FileResult | None]:
                return [self._lookup(*lookup) for lookup in chunk]

            size = LOOKUP_CHUNK
            chunks = [lookups[start:start + size] for start in range(0, len(lookups), size)]
            with ThreadPoolExecutor(threads, thread_name_prefix="rtglint-cache") as pool:
                hits = [hit for found in pool.map(look_up, chunks) for hit in found]
        kept = iter(hits)
        found = [None if path == STDIN_PATH else next(kept) for path, _ in tasks]
        self.hits += sum(result is not None for result in found)
        return found

    def put(self, path: str, options: LintOptions, linted: Linted) -> None:
        """Keep ``linted`` (when it may be kept); a failure to write is remembered in
        :attr:`write_error`, never raised."""
        if path == STDIN_PATH or linted.digest is None or linted.consulted is None or self.write_error:
            return  # not to be kept; or the cache cannot be written (read-only, full)
        data = HEADER + pickle.dumps((linted.digest, linted.consulted, linted.result), protocol=5)
        entry = self._entry(path, options)
        try:
            self._prepare()
            entry.parent.mkdir(parents=True, exist_ok=True)
            handle, temporary = tempfile.mkstemp(prefix=".entry-", dir=entry.parent)
            try:
                with os.fdopen(handle, "wb") as out:
                    out.write(data)
                os.replace(temporary, entry)
            except BaseException:
                _remove(temporary)
                raise
        except OSError as error:
            self.write_error = f"{error.strerror or error}: {getattr(error, 'filename', '') or entry}"
            return
        self.writes += 1

    def _prepare(self) -> None:
        """The cache folder, with its CACHEDIR.TAG and .gitignore."""
        if self._prepared:
            return
        self.directory.mkdir(parents=True, exist_ok=True)
        for name, text in (("CACHEDIR.TAG", CACHEDIR_TAG), (".gitignore", GITIGNORE)):
            marker = self.directory / name
            if not marker.exists():
                marker.write_text(text, encoding="utf-8")
        self._prepared = True


def _remove(path: str) -> None:
    try:
        os.unlink(path)
    except OSError:
        pass
