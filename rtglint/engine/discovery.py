"""Command-line arguments to the files a run lints.

An argument is a file (linted whatever its name: AnimRTG streams have no extension), a
folder (walked for ``*.rtg`` in any letter case), a glob pattern (``**`` included, for
when the shell did not expand it) or ``-`` for standard input. An argument that matches
nothing is handed on all the same, so that the engine reports it (RTG001) instead of the
run silently checking less than it was asked to.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

from rtglint.config.options import STDIN_PATH

ASSET_SUFFIX = ".rtg"
SKIPPED_DIRS = frozenset({".git", ".rtglint_cache", "__pycache__", "node_modules", ".venv", "venv"})
_GLOB_MAGIC = frozenset("*?[")


def is_pattern(argument: str) -> bool:
    """Whether ``argument`` holds glob syntax (``*``, ``?`` or ``[``)."""
    return any(char in _GLOB_MAGIC for char in argument)


def is_asset_name(name: str) -> bool:
    """Whether a file met while walking a folder is linted: ``*.rtg``, any letter case."""
    return name.lower().endswith(ASSET_SUFFIX) and len(name) > len(ASSET_SUFFIX)


def _real(path: str) -> str:
    return os.path.realpath(path)


def walk_folder(root: str) -> tuple[list[str], list[str]]:
    """The ``*.rtg`` files under ``root`` and the folders under it that could not be read.

    Symlinked folders are followed, but never into a folder already visited, so a symlink
    loop ends; they are entered after every plain folder, so that a file reachable both ways
    is listed under its plain name. Tool and VCS folders (:data:`SKIPPED_DIRS`) are skipped.
    """
    files: list[str] = []
    unreadable: list[str] = []
    visited: set[str] = set()
    plain: list[str] = [root]
    linked: list[str] = []
    while plain or linked:
        folder = plain.pop() if plain else linked.pop(0)
        real = _real(folder)
        if real in visited:
            continue
        visited.add(real)
        try:
            entries = sorted(os.scandir(folder), key=lambda entry: entry.name)
        except FileNotFoundError:
            continue  # vanished during the walk: nothing left to lint there
        except OSError:
            unreadable.append(folder)
            continue
        for entry in entries:
            path = os.path.join(folder, entry.name)
            if _is_dir(entry):
                if entry.name not in SKIPPED_DIRS:
                    (linked if entry.is_symlink() else plain).append(path)
            elif is_asset_name(entry.name):
                files.append(path)
    return files, unreadable


def _is_dir(entry: os.DirEntry[str]) -> bool:
    try:
        return entry.is_dir()  # follows symlinks; a dangling one is not a folder
    except OSError:
        return False


def _skipped_by_pattern(match: str, pattern: str) -> bool:
    """A match inside a skipped folder the pattern did not name itself (``**`` into venv/)."""
    named = set(pattern.replace("\\", "/").split("/"))
    folders = match.replace("\\", "/").split("/")[:-1]
    return any(part in SKIPPED_DIRS and part not in named for part in folders)


def expand_pattern(pattern: str) -> tuple[list[str], list[str]]:
    """The files a glob pattern matches (folders it matches are walked) and the folders that
    could not be read. A symlink loop under ``**`` matches one file under many names; only
    the shortest name is kept."""
    import glob

    found: list[str] = []
    unreadable: list[str] = []
    for match in glob.glob(pattern, recursive=True):
        if _skipped_by_pattern(match, pattern):
            continue
        if os.path.isdir(match):
            files, folders = walk_folder(match)
            found.extend(files)
            unreadable.extend(folders)
        else:
            found.append(match)
    seen: set[str] = set()
    unique: list[str] = []
    for path in sorted(found, key=lambda path: (len(path), path)):
        real = _real(path)
        if real not in seen:
            seen.add(real)
            unique.append(path)
    return unique, unreadable


def _expand_one(argument: str) -> tuple[list[str], list[str]]:
    if argument == STDIN_PATH:
        return [STDIN_PATH], []
    if os.path.isdir(argument):
        return walk_folder(argument)
    if os.path.lexists(argument):
        return [argument], []  # a file (or a dangling symlink the engine reports)
    if is_pattern(argument):
        return expand_pattern(argument)
    return [], []


def _normal(path: str) -> str:
    return path if path == STDIN_PATH else os.path.normpath(path)


def expand(paths: Sequence[str]) -> tuple[list[str], list[str]]:
    """The files to lint, sorted and de-duplicated, and the arguments that matched none (a
    missing path, a folder without ``*.rtg`` files, a pattern matching nothing) followed by
    the folders found unreadable while walking. The caller lints those too, so that each is
    reported (RTG001) rather than silently skipped."""
    files: set[str] = set()
    unmatched: list[str] = []
    for argument in paths:
        found, unreadable = _expand_one(argument)
        files.update(_normal(path) for path in found)
        if not found and not unreadable:
            unreadable = [argument]
        unmatched.extend(path for path in unreadable if path not in unmatched)
    return sorted(files), unmatched


def describe_unmatched(argument: str) -> str:
    """Why an argument (or folder) that :func:`expand` returned as unmatched gave no file."""
    if os.path.isdir(argument):
        try:
            os.scandir(argument).close()
        except OSError as error:
            return f"the folder {argument} cannot be read: {error.strerror or error}"
        return f"the folder {argument} holds no *.rtg files"
    if not os.path.lexists(argument) and is_pattern(argument):
        return f"no file matches the pattern {argument}"
    return f"{argument}: no such file or folder"
