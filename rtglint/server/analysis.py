"""The lint of each buffer's version, shared by every feature, and when it runs.

One :func:`analyse` per version: the engine's own :func:`rtglint.engine.file.lint_document`
on the buffer's bytes, under the options the command line would use for the document's
path, with the companion files (``.bin``, textures) of the document's folder, then the
baseline and limits step of every run: the same findings ``rtglint check`` reports for the
same text. It gives the :class:`~rtglint.model.document.Document` the lint built too, which
hovers, symbols and go-to-definition read: nothing is parsed twice.

:class:`Scheduler` runs the lints one at a time in a worker thread, so the server answers
while a big file is linted. Changes are linted once they pause (:data:`DEBOUNCE` seconds
after the last); opening and saving lint at once. A lint that finishes after its buffer
changed again is dropped, never published, and the newest version is linted next. A request
(a hover, a code action) waits for the lint of the version it is about.
"""

from __future__ import annotations

import asyncio
import logging
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import field
from pathlib import Path
from typing import TYPE_CHECKING, TypeVar

from rtglint.config.options import LintOptions
from rtglint.engine.file import internal_error, lint_document, with_baseline_and_limits
from rtglint.reading.companions import FolderResources
from rtglint.reading.file_bytes import trim_heap
from rtglint.results.diagnostics import FileResult
from rtglint.server.documents import OpenDocument
from rtglint.server.positions import UTF16, LineMap
from rtglint.server.settings import ConfigProblem, ServerSettings
from rtglint.support.records import record

if TYPE_CHECKING:
    from lsprotocol import types

    from rtglint.fixes.passes import Fixed
    from rtglint.model.document import Document
    from rtglint.results.diagnostics import Diagnostic
    from rtglint.server.sections import Section

logger = logging.getLogger(__name__)

DEBOUNCE = 0.3  # seconds after the last change before a lint starts
T = TypeVar("T")


@record(frozen=False, eq=False)
class Kept:
    """What the features make of one analysed version, each once: a field is made by the
    function named beside it the first time a request needs it (None until then)."""

    diagnostics: list[tuple[Diagnostic, types.Diagnostic]] | None = None  # diagnostics.lsp_diagnostics
    sections: list[Section] | None = None  # symbols: the outline, for symbols and folds
    fixed: Fixed | None = None  # actions.fixed: every safe fix applied
    object_starts: list[int] | None = None  # targets: the first line of each object


@record(eq=False)
class Analysis:
    """One version of one buffer, linted. ``linted`` is the engine's result (before the
    baseline and limits: what the fixes start from), ``result`` what ``rtglint check``
    reports; ``document`` the model the rules read (None when nothing was parsed);
    ``problem`` a configuration that cannot be used (then it is the only diagnostic);
    ``excluded`` a document its configuration leaves out (no diagnostics)."""

    buffer: OpenDocument
    options: LintOptions
    linted: FileResult
    result: FileResult
    document: Document | None
    lines: LineMap
    problem: ConfigProblem | None = None
    excluded: bool = False
    kept: Kept = field(default_factory=Kept)  # what the features make of this version

    @property
    def version(self) -> int | None:
        return self.buffer.version

    @property
    def path(self) -> str:
        """The path the lint names the document by (its URI for an untitled buffer)."""
        return self.buffer.path or self.buffer.uri


def analyse(buffer: OpenDocument, settings: ServerSettings, encoding: str = UTF16) -> Analysis:
    """Lint one version of a buffer as ``rtglint check`` lints the file it is. Never raises:
    a bug outside the engine (which reports its own as RTG900) is RTG900 too."""
    try:
        return _analysed(buffer, settings, encoding)
    except Exception as error:
        logger.exception("linting %s failed", buffer.uri)
        options = LintOptions()
        result = internal_error(buffer.path or buffer.uri, "the language server",
                                f"{type(error).__name__}: {error}", options)
        return Analysis(buffer, options, result, result, None, LineMap(buffer.data, encoding))


def _analysed(buffer: OpenDocument, settings: ServerSettings, encoding: str) -> Analysis:
    resolved = settings.resolve(buffer.path)
    resources = FolderResources(Path(buffer.path).parent) if buffer.path else None
    path = buffer.path or buffer.uri
    linted, document = lint_document(buffer.data, path, resolved.options, resources, exact=False)
    trim_heap()  # the lint's temporaries: a long-lived process would keep their heap
    return Analysis(buffer, resolved.options, linted, with_baseline_and_limits(linted, resolved.options),
                    document, LineMap(buffer.data, encoding), resolved.problem, resolved.excluded)


def prepare_engine() -> None:
    """Import and build what the first lint would: the parser of each dialect and every
    rule (a third of a second, which the first document then does not wait for)."""
    from rtglint.parse.grammars import parser
    from rtglint.reading.dialect import Dialect
    from rtglint.rules.registry import all_rules

    all_rules()
    for dialect in Dialect:
        parser(dialect)


@record(frozen=False)
class _State:
    """A document's place in the schedule."""

    timer: asyncio.TimerHandle | None = None
    running: bool = False
    again: bool = False  # the buffer changed while it was linted: lint it once more
    latest: Analysis | None = None
    waiting: list[asyncio.Future[Analysis | None]] = field(default_factory=list)


class Scheduler:
    """When each open document is linted, and what becomes of each lint (module docstring).
    ``current(uri)`` gives the document's buffer, ``lint(buffer)`` lints it (in the worker
    thread) and ``publish(analysis)`` is called, in the event loop, for each lint of a
    version that is still the document's."""

    def __init__(self, current: Callable[[str], OpenDocument | None],
                 lint: Callable[[OpenDocument], Analysis],
                 publish: Callable[[Analysis], None], *, delay: float = DEBOUNCE) -> None:
        self._buffer = current
        self._lint = lint
        self._publish = publish
        self.delay = delay
        self._states: dict[str, _State] = {}
        self._worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="rtglint-lint")
        self.linted = 0  # lints run (for the tests: a burst of changes is linted once)
        self.dropped = 0  # lints whose buffer had changed when they finished

    def prepare(self) -> None:
        """Have the worker load what every lint needs (the parser, its grammars, the rules)
        while the client is still sending the first document."""
        self._worker.submit(prepare_engine)

    async def in_worker(self, work: Callable[[], T]) -> T:
        """``work()`` run in the worker, after the lints before it (a fix-all's passes: lints
        too, which would hold up every message if they ran here)."""
        return await asyncio.get_running_loop().run_in_executor(self._worker, work)

    def _state(self, uri: str) -> _State:
        return self._states.setdefault(uri, _State())

    def touch(self, uri: str, *, at_once: bool = False) -> None:
        """The document changed (or was opened, saved, or its configuration changed): lint
        it after the pause, or ``at_once``."""
        state = self._state(uri)
        if state.timer is not None:
            state.timer.cancel()
            state.timer = None
        if at_once or self.delay <= 0:
            self._start(uri)
        else:
            state.timer = asyncio.get_running_loop().call_later(self.delay, self._start, uri)

    def _start(self, uri: str) -> None:
        state = self._state(uri)
        state.timer = None
        if state.running:
            state.again = True
            return
        buffer = self._buffer(uri)
        if buffer is None:
            return
        state.running = True
        self.linted += 1
        future = asyncio.get_running_loop().run_in_executor(self._worker, self._lint, buffer)
        future.add_done_callback(lambda done: self._finished(uri, buffer, done))

    def _finished(self, uri: str, buffer: OpenDocument, done: asyncio.Future[Analysis]) -> None:
        state = self._states.get(uri)
        if state is None:  # closed meanwhile
            return
        state.running = False
        analysis: Analysis | None = None
        if done.cancelled():
            pass
        elif done.exception() is not None:
            error = done.exception()
            logger.error("linting %s failed", uri, exc_info=error)
        else:
            analysis = done.result()
        current = self._buffer(uri)
        if current is not None and current is buffer and analysis is not None:
            state.latest = analysis
            self._publish(analysis)
            waiting, state.waiting = state.waiting, []
            for future in waiting:
                if not future.done():
                    future.set_result(analysis)
        elif current is not None and current is not buffer:
            self.dropped += 1
        else:  # the lint itself failed: nothing to wait for
            waiting, state.waiting = state.waiting, []
            for future in waiting:
                if not future.done():
                    future.set_result(None)
        if state.again:
            state.again = False
            if state.timer is None:
                self._start(uri)

    async def analysis(self, uri: str) -> Analysis | None:
        """The lint of the document's current buffer, waiting for it if need be (None: the
        document is not open, or its lint failed)."""
        buffer = self._buffer(uri)
        if buffer is None:
            return None
        state = self._state(uri)
        if state.latest is not None and state.latest.buffer is buffer:
            return state.latest
        future: asyncio.Future[Analysis | None] = asyncio.get_running_loop().create_future()
        state.waiting.append(future)
        if state.timer is not None or not state.running:
            self.touch(uri, at_once=True)
        return await future

    def latest(self, uri: str) -> Analysis | None:
        state = self._states.get(uri)
        return state.latest if state is not None else None

    def forget(self, uri: str) -> None:
        """The document was closed."""
        state = self._states.pop(uri, None)
        if state is None:
            return
        if state.timer is not None:
            state.timer.cancel()
        for future in state.waiting:
            if not future.done():
                future.set_result(None)

    def open_documents(self) -> list[str]:
        return list(self._states)

    def close(self) -> None:
        """Stop: a lint that is running is left to end alone, none is started."""
        for uri in list(self._states):
            self.forget(uri)
        self._worker.shutdown(wait=False, cancel_futures=True)
