"""Linting many files in worker processes (``--jobs N``).

**Start method.** Workers come from a ``forkserver``: a clean server process, started once
per run, imports the engine, the parser and the rules (:data:`PRELOAD`) and nothing else
(not the CLI, click, typer, the reporters or rich), and each worker is forked from it with
all of that already imported, so no worker re-imports anything. ``fork`` of the main
process would be as cheap, but the main process may have threads by then (the cache's
hashing threads) and forking a process with threads can
leave a lock held forever in the child (Python 3.12 warns about it); ``spawn`` re-imports
everything in every worker. Where there is no forkserver (Windows), ``spawn`` is used.

**Batches.** Files are sent in batches, largest files first, each batch about a fixed share
of the bytes still to send (guided scheduling): big batches while there is much left, small
ones at the end, so that 2,000 small files pay for a few dozen round trips and the workers
finish together even when one file is much larger than the others.

**Failures.** A bug while linting a file is RTG900 in the worker, as in the main process.
A worker that dies (a crash in native code, the out-of-memory killer) breaks the pool: each
worker notes in shared memory which file it is on, the files that were being linted when it
broke are linted again each alone in a one-worker pool, and one that kills that worker too
is RTG900 for that file; every other file is linted again normally. Any other failure of a
batch (a result that cannot be sent back) lints its files in the main process. The workers
ignore nothing: Ctrl-C stops them (SIGINT's default action, no traceback) and the main
process cancels what is left.
"""

from __future__ import annotations

import signal
import sys
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from dataclasses import replace
from typing import TYPE_CHECKING, Any

from rtglint.config.options import LintOptions
from rtglint.engine.file import Linted, file_size, internal_error, lint_file
from rtglint.reading.file_bytes import keep_freed_heap
from rtglint.rules.registry import RULE_MODULES
from rtglint.support.tuning import BATCH_SHARE, FILE_WEIGHT, MAX_BATCH_FILES, MIN_BATCH_WORK

if TYPE_CHECKING:
    from multiprocessing.context import BaseContext

# what the forkserver imports once, for every worker forked from it
PRELOAD = ("rtglint.engine.pool", "rtglint.parse.builder", *RULE_MODULES)
CRASH = "the worker process died while linting this file (a crash in native code or a kill)"

Task = tuple[str, LintOptions]
Sink = Callable[[int, Linted], None]  # told each task's result, once, as soon as it is known


# --- in the worker -----------------------------------------------------------------------

_slot = -1
_current: Any = None  # multiprocessing Array: the task index each worker is on


def start_worker(current: Any, next_slot: Any) -> None:
    """Pool initializer: take a slot in ``current``; let Ctrl-C end the worker quietly; keep
    the heap's freed memory."""
    global _slot, _current
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    keep_freed_heap()  # as the command line's own process (a forkserver's worker starts afresh)
    with next_slot.get_lock():
        _slot = next_slot.value
        next_slot.value += 1
    _current = current


def lint_batch(batch: Sequence[tuple[int, str, LintOptions]], keep: bool) -> list[tuple[int, Linted]]:
    """Lint a batch of (task index, path, options) in a worker."""
    out: list[tuple[int, Linted]] = []
    for index, path, options in batch:
        if _current is not None and 0 <= _slot < len(_current):
            _current[_slot] = index
        try:
            linted = lint_file(path, options, keep=keep)
        except Exception as error:  # lint_file does not raise; this is the last safety net
            linted = Linted(internal_error(path, "a worker process", f"{type(error).__name__}: {error}", options))
        out.append((index, linted))
    return out


# --- in the main process -----------------------------------------------------------------


def pool_context() -> BaseContext:
    import multiprocessing

    if "forkserver" in multiprocessing.get_all_start_methods():
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(list(PRELOAD))
        return context
    return multiprocessing.get_context("spawn")


def batches(sizes: Sequence[int], workers: int) -> list[list[int]]:
    """Task indices in batches: largest first, each batch about 1/(workers × BATCH_SHARE)
    of the work not yet batched (a file's size plus FILE_WEIGHT; at least MIN_BATCH_WORK,
    at most MAX_BATCH_FILES files)."""
    order = sorted(range(len(sizes)), key=lambda i: (-sizes[i], i))
    remaining = sum(sizes) + FILE_WEIGHT * len(sizes)
    out: list[list[int]] = []
    current: list[int] = []
    work = 0
    for index in order:
        current.append(index)
        work += sizes[index] + FILE_WEIGHT
        budget = max(remaining // (workers * BATCH_SHARE), MIN_BATCH_WORK)
        if work >= budget or len(current) >= MAX_BATCH_FILES:
            out.append(current)
            remaining -= work
            current, work = [], 0
    if current:
        out.append(current)
    return out


class _Round:
    """One pool: which tasks it finished, which batches failed, and which tasks the workers
    were on when the pool broke."""

    def __init__(self) -> None:
        self.done: set[int] = set()
        self.failed: list[int] = []  # a batch failed for another reason than a dead worker
        self.broken = False
        self.in_flight: set[int] = set()


def _run_round(tasks: Sequence[Task], indices: Sequence[int], workers: int, keep: bool, sink: Sink) -> _Round:
    context = pool_context()
    current = context.Array("q", [-1] * workers, lock=False)
    next_slot = context.Value("i", 0)
    outcome = _Round()
    sizes = [file_size(tasks[i][0]) for i in indices]
    plan = [[indices[k] for k in group] for group in batches(sizes, workers)]
    executor = ProcessPoolExecutor(workers, mp_context=context, initializer=start_worker,
                                   initargs=(current, next_slot))
    try:
        pending: dict[Future[list[tuple[int, Linted]]], list[int]] = {}
        with _main_script_hidden():  # the workers start at the first submissions
            for group in plan:
                batch = [(i, tasks[i][0], tasks[i][1]) for i in group]
                pending[executor.submit(lint_batch, batch, keep)] = group
        while pending:
            finished, _ = wait(pending, return_when=FIRST_COMPLETED)
            for future in finished:
                group = pending.pop(future)
                try:
                    results = future.result()
                except BrokenProcessPool:
                    outcome.broken = True
                    continue
                except Exception:
                    outcome.failed += group
                    continue
                for index, linted in results:
                    outcome.done.add(index)
                    sink(index, linted)
        if outcome.broken:
            outcome.in_flight = {int(i) for i in current if i >= 0} - outcome.done
    except BaseException:
        _stop(executor)
        raise
    executor.shutdown(wait=True)
    return outcome


@contextmanager
def _main_script_hidden() -> Iterator[None]:
    """While workers start, the main module has neither a spec nor a file.

    multiprocessing runs the main script again in every spawned or forkserver child (as
    ``__mp_main__``), so that functions defined in it can be unpickled there. The workers
    run :func:`lint_batch` of this module and need nothing of it, and the ``rtglint``
    console script would import the CLI, click and typer into every worker. Without a spec
    or a file there is no script to run again."""
    main = sys.modules.get("__main__")
    if main is None:
        yield
        return
    saved = {name: main.__dict__[name] for name in ("__spec__", "__file__") if name in main.__dict__}
    main.__dict__.pop("__file__", None)
    main.__dict__["__spec__"] = None
    try:
        yield
    finally:
        main.__dict__.pop("__spec__", None)
        main.__dict__.update(saved)


def _stop(executor: ProcessPoolExecutor) -> None:
    """Cancel what is queued and end the workers now (Ctrl-C)."""
    executor.shutdown(wait=False, cancel_futures=True)
    terminate = getattr(executor, "terminate_workers", None)  # Python 3.14
    if terminate is not None:
        terminate()
        return
    for process in list((getattr(executor, "_processes", None) or {}).values()):
        if process.is_alive():
            process.terminate()


def lint_in_pool(tasks: Sequence[Task], jobs: int, sink: Sink, *, keep: bool = False) -> None:
    """Lint ``tasks`` in at most ``jobs`` worker processes; ``sink(index, linted)`` is told
    each task's result once, in the order they arrive."""
    # the workers need neither the baseline nor the limits (applied afterwards, here)
    sent = [(path, replace(options, baseline=None, max_per_rule=None)) for path, options in tasks]
    done: set[int] = set()

    def deliver(index: int, linted: Linted) -> None:
        if index not in done:
            done.add(index)
            sink(index, linted)

    def in_process(indices: Sequence[int]) -> None:
        for index in indices:
            if index not in done:
                deliver(index, lint_file(*tasks[index], keep=keep))

    pending = list(range(len(sent)))
    while pending:
        try:
            outcome = _run_round(sent, pending, max(1, min(jobs, len(pending))), keep, deliver)
        except Exception:  # no worker could be started (a sandbox, no file descriptors left)
            in_process(pending)
            break
        in_process(outcome.failed)
        if not outcome.broken:
            break
        suspects = sorted(outcome.in_flight)
        if not suspects and not outcome.done:  # the workers died before taking any file
            in_process(pending)
            break
        for index in suspects:
            alone = _run_round(sent, [index], 1, keep, deliver)
            if index in alone.done:
                continue
            if alone.broken:
                path, options = tasks[index]
                deliver(index, Linted(internal_error(path, "a worker process", CRASH, options)))
            else:
                in_process([index])
        pending = [index for index in pending if index not in done]
