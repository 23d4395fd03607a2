"""Companion files of an asset (the rtg18 ``.bin``, material texture paths), read safely.

Rules never open files: they ask a :class:`FolderResources` made for the asset's folder.
What a file names is untrusted input, so:

* a name is resolved inside the asset's folder only: absolute names (POSIX, Windows drive
  or UNC, drive-relative ``C:x``), ``..`` escapes and symlinks whose target leaves the
  folder are refused without being opened (``unsafe``);
* only regular files are opened: the type comes from ``stat`` first, the file is opened
  non-blocking and without following a symlink at its last component, and checked again
  with ``fstat`` (a FIFO, socket or device swapped in between is still refused), so that
  nothing named by a file can hang a run;
* of a ``.bin`` only the header bytes are read (at most :data:`HEADER_READ_LIMIT`); its
  size comes from ``stat``;
* texture paths are only looked up (``stat``), never opened, and only inside the asset's
  folder tree;
* nothing is ever written or created.

Answers are cached per name, so every rule of one file sees the same answer even when the
folder changes during the run.

**What a result depends on.** A result of an rtg18 file with a TEXTURE_TABLE depends on its ``.bin`` (RTG5xx: present,
regular, its size, its header bytes), and one of an rtg20 file with material texture paths
on whether those paths exist (RTG802). Rules learn about companion files only through
:class:`~rtglint.rules.registry.Resources`, so :class:`ConsultedResources` records each question
and its answer while a file is linted; the result cache keeps them with the result and
:func:`still_answered` asks the same questions again before it serves the result. When
every answer is the same, the rules would see exactly what they saw and find exactly what
they found; when any differs (a ``.bin`` resized or rewritten in its header, a texture
added or removed, a name that became a symlink out), the file is linted again.

The answers are compared, not the files' stat: what the rules cannot see (the pixels of a
``.bin`` past its header, a texture's contents, a new mtime) cannot change a result.
Asking again goes through :class:`~rtglint.reading.companions.FolderResources`, so it is exactly as
careful as linting: nothing outside the asset's folder is looked at, nothing is written.
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path, PurePosixPath, PureWindowsPath

from rtglint.support.records import record

HEADER_READ_LIMIT = 1 << 16
MAX_NAME_LENGTH = 4096


@record
class BinInfo:
    status: str  # ok | missing | unsafe | not-regular | unreadable
    reason: str = ""
    size: int = 0
    header: bytes = b""


def _is_absolute(name: str) -> bool:
    windows = PureWindowsPath(name)
    return (PurePosixPath(name).is_absolute() or windows.is_absolute() or bool(windows.drive)
            or name.startswith(("\\", "/")))


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISSOCK(mode):
        return "a socket"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    return "not a regular file"


def _why(error: OSError) -> str:
    return error.strerror or str(error)


class FolderResources:
    """Companion files beside one asset."""

    def __init__(self, folder: str | os.PathLike[str]) -> None:
        self.folder = os.fspath(folder)  # (not a Path: made for every file linted, and only realpath reads it)
        self._bins: dict[tuple[str, int], BinInfo] = {}
        self._textures: dict[str, bool | None] = {}

    def resolve(self, name: str) -> tuple[Path | None, str]:
        """Where ``name`` is inside the folder (None and why, when it is refused): how a
        writer checks where a file named by the asset (its ``.bin``) may go."""
        return self._resolve(name)

    def _resolve(self, name: str) -> tuple[Path | None, str]:
        """The real path of ``name`` inside the folder, or None and why it is refused.

        Symlinks are followed by hand, one component at a time, so that nothing outside the
        folder is ever looked at, not even by ``lstat``: a link whose target leaves the
        folder is refused from its text alone."""
        if not name:
            return None, "it is empty"
        if "\x00" in name or len(name) > MAX_NAME_LENGTH:
            return None, "it is not a usable file name"
        if _is_absolute(name):
            return None, "it is an absolute path"
        parts = _parts(name)
        if ".." in parts:
            return None, "it leaves the asset's folder (..)"
        try:
            root = os.path.realpath(self.folder)
        except (OSError, ValueError):
            return None, "the asset's folder cannot be resolved"
        try:
            real = _walk_inside(root, parts)
        except _Escape:
            return None, "a symlink takes it out of the asset's folder"
        except _Loop:
            return None, "it cannot be resolved (a symlink loop)"
        except (OSError, ValueError):
            return None, "it cannot be resolved"
        return Path(real), ""

    def bin_file(self, name: str, header_bytes: int) -> BinInfo:
        """What the ``.bin`` called ``name`` is, with its first ``header_bytes`` bytes."""
        key = (name, header_bytes)
        if key not in self._bins:
            self._bins[key] = self._bin_file(name, header_bytes)
        return self._bins[key]

    def _bin_file(self, name: str, header_bytes: int) -> BinInfo:
        return self._read_bin(name, 0, max(0, min(int(header_bytes), HEADER_READ_LIMIT)))

    def bin_range(self, name: str, start: int, size: int) -> BinInfo:
        """Bytes ``start:start + size`` of the ``.bin`` called ``name`` (fewer where the file
        is shorter), as :meth:`bin_file` reads its header: inside the folder, a regular file
        only. Not cached: the Python API reads a texture's pixels with it."""
        return self._read_bin(name, max(0, int(start)), max(0, int(size)))

    def _read_bin(self, name: str, start: int, want: int) -> BinInfo:
        """What the ``.bin`` called ``name`` is, with its bytes ``start:start + want``."""
        path, reason = self._resolve(name)
        if path is None:
            return BinInfo("unsafe", reason)
        try:
            info = os.stat(path)
        except (FileNotFoundError, NotADirectoryError):
            return BinInfo("missing", "no such file")
        except OSError as error:
            return BinInfo("unreadable", _why(error))
        except ValueError:
            return BinInfo("unsafe", "it is not a usable file name")
        if not stat.S_ISREG(info.st_mode):
            return BinInfo("not-regular", f"it is {_kind(info.st_mode)}", info.st_size)
        want = max(0, min(want, info.st_size - start))
        flags = (os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOFOLLOW", 0)
                 | getattr(os, "O_NOCTTY", 0) | getattr(os, "O_BINARY", 0))
        try:
            fd = os.open(path, flags)
        except FileNotFoundError:
            return BinInfo("missing", "it vanished before it could be read")
        except OSError as error:
            if error.errno == errno.ELOOP:  # swapped for a symlink after it was resolved
                return BinInfo("unsafe", "a symlink takes it out of the asset's folder")
            return BinInfo("unreadable", _why(error), info.st_size)
        try:
            opened = os.fstat(fd)
            if not stat.S_ISREG(opened.st_mode):  # swapped between stat and open
                return BinInfo("not-regular", f"it is {_kind(opened.st_mode)}")
            if start:
                os.lseek(fd, start, os.SEEK_SET)
            header = _read_up_to(fd, want)
        except OSError as error:
            return BinInfo("unreadable", _why(error), info.st_size)
        finally:
            os.close(fd)
        return BinInfo("ok", "", opened.st_size, header)

    def texture_exists(self, path: str) -> bool | None:
        """Whether a relative texture path exists inside the asset's folder tree (``stat``
        only, never opened); None when it is not looked up (absolute, outside, unusable)."""
        if path not in self._textures:
            self._textures[path] = self._texture_exists(path)
        return self._textures[path]

    def _texture_exists(self, path: str) -> bool | None:
        resolved, _ = self._resolve(path)
        if resolved is None:
            return None
        try:
            os.stat(resolved)
        except (FileNotFoundError, NotADirectoryError):
            return False
        except (OSError, ValueError):
            return None
        return True


MAX_SYMLINKS = 40


class _Escape(Exception):
    """A symlink (or ``..`` in its target) leads out of the folder."""


class _Loop(Exception):
    """More than :data:`MAX_SYMLINKS` symlinks on the way."""


def _parts(name: str) -> list[str]:
    return [part for part in name.replace("\\", "/").split("/") if part not in ("", ".")]


def _inside(root: str, path: str) -> bool:
    return path == root or path.startswith(root.rstrip(os.sep) + os.sep)


def _walk_inside(root: str, parts: list[str]) -> str:
    """Resolve ``parts`` from the real folder ``root``: ``lstat`` only paths inside it, follow
    symlinks by their text, and raise :class:`_Escape` as soon as a target leaves it."""
    pending = list(reversed(parts))
    current = root
    hops = 0
    while pending:
        part = pending.pop()
        if part in ("", "."):
            continue
        if part == "..":
            if current == root:
                raise _Escape
            current = os.path.dirname(current)
            continue
        candidate = os.path.join(current, part)
        try:
            info = os.lstat(candidate)
        except (FileNotFoundError, NotADirectoryError):
            # nothing there: the rest is a name inside the folder that does not exist
            return os.path.join(candidate, *reversed(pending)) if pending else candidate
        if not stat.S_ISLNK(info.st_mode):
            current = candidate
            continue
        hops += 1
        if hops > MAX_SYMLINKS:
            raise _Loop
        target = os.readlink(candidate)
        if _is_absolute(target):
            target = os.path.normpath(target)
            if not _inside(root, target):
                raise _Escape
            current = root
            pending.extend(reversed(_parts(os.path.relpath(target, root))))
        else:
            pending.extend(reversed(_parts(target) if target.strip("/") else []))
    return current


def _read_up_to(fd: int, want: int) -> bytes:
    """Up to ``want`` bytes from the start of ``fd`` (short reads are retried; a file that
    shrank gives fewer)."""
    chunks: list[bytes] = []
    left = want
    while left > 0:
        chunk = os.read(fd, left)
        if not chunk:
            break
        chunks.append(chunk)
        left -= len(chunk)
    return b"".join(chunks)

# ("bin", name, header_bytes, (status, reason, size, header)) or ("texture", path, exists)
Question = tuple[str, str, int, tuple[str, str, int, bytes]] | tuple[str, str, bool | None]
Consulted = tuple[Question, ...]


class ConsultedResources:
    """The companion files beside one asset, remembering every answer given."""

    def __init__(self, folder: str | os.PathLike[str]) -> None:
        self.resources = FolderResources(folder)
        self._asked: dict[tuple[str, str, int], Question] = {}

    def bin_file(self, name: str, header_bytes: int) -> BinInfo:
        info = self.resources.bin_file(name, header_bytes)
        answer = (info.status, info.reason, info.size, info.header)
        self._asked.setdefault(("bin", name, header_bytes), ("bin", name, header_bytes, answer))
        return info

    def texture_exists(self, path: str) -> bool | None:
        exists = self.resources.texture_exists(path)
        self._asked.setdefault(("texture", path, 0), ("texture", path, exists))
        return exists

    @property
    def consulted(self) -> Consulted:
        """The questions asked, in the order first asked."""
        return tuple(self._asked.values())


def still_answered(folder: str | os.PathLike[str], consulted: Consulted) -> bool:
    """Whether every question of ``consulted`` gets the same answer today."""
    if not consulted:
        return True
    resources = FolderResources(folder)
    for question in consulted:
        if question[0] == "bin" and len(question) == 4:
            _, name, header_bytes, answer = question
            info = resources.bin_file(name, header_bytes)
            if (info.status, info.reason, info.size, info.header) != answer:
                return False
        elif question[0] == "texture" and len(question) == 3:
            _, path, exists = question
            if resources.texture_exists(path) != exists:
                return False
        else:  # a question this version does not know: never trust the result
            return False
    return True
