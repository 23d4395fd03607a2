"""Layout trivia: the white space a file was read with where it is not its profile's own.

``write(load(x))`` gives back ``x`` byte for byte when ``x`` is laid out as its exporter
lays files out, and also when a hand has been at it: a TAB before a line, two spaces
between a tag and its value, a blank line taken out or added. As tomlkit keeps the
``Trivia`` of each item (its indent, the white space after it) and LibCST gives each
statement its ``leading_lines``, each *section* of an :class:`~rtglint.asset.model.Asset`
keeps the white space of its own keyword lines in its ``layout``:

* the asset itself: the header lines, ``NUMBER_OF_OBJECTS``, the flags, ``TEXTURE_MODE``,
  ``MATERIAL_LIST`` / ``END_MATERIAL_LIST`` and the end of the file (:data:`END_OF_FILE`);
* each ``Material`` (``MATERIAL``, ``NAME``, ``AMBIENT``, ..., ``TEXTURE_FILENAME``), the
  ``Hierarchy`` (``HIERARCHY_LIST``, ``END_HIERARCHY_LIST``), each ``HierarchyNode``
  (``node``: the ``<level> <G|P> <name>`` line; ``tran:``, ``ltm0:``, ...), each ``RtgObject``
  (``OBJECT_START``, ``USES_MATERIAL``, ``VERTEX``, ``NORMAL``, ..., ``POLYGON``,
  ``OBJECT_END``), the ``TextureTable`` and each ``TextureEntry`` (``entry``), the
  ``Animation``, each ``Frame`` (``FRAME``) and ``FrameRecord`` (``OBJECT``, ``tran:``, ...).

``layout`` is None where every line of the section is as the profile writes it (so a file
in its exporter's layout costs nothing), else a dict from the line's key (its tag, as
above; a second texture path is ``TEXTURE_FILENAME#1``) to a :class:`LineLayout` holding
only what differs. A line's blank lines are those *before* it (LibCST's leading lines),
so the blank line after a material is the ``leading`` of the line that follows it.

What is kept is white space only, so it never changes what a reader reads. Not kept (the
profile's layout is written): the rows of the VERTEX, COLOR, NORMAL and TEXCOORD lists and
the POLYGON lines (their indents, gaps, trailing spaces and the blank lines among them),
AnimRTG stream lines, how a number is spelled (``0.1`` is written ``0.100000`` in Maya's
layout), mixed line ends (the asset has one ``newline``) and a last line without a line end.

An edit keeps what still applies: a line keeps its layout as long as the writer writes it,
whatever its values become (its blank lines, indent and trailing white space always, its
gaps while it has as many words); a line the file did not have (in a section made in
Python, or a texture path set) is laid out as the profile lays it out, and a line no
longer written takes its layout with it. A layout is applied only where the asset is
written in its own dialect and profile, and not with ``write(..., layout=False)``. It is
found when a file is loaded (:func:`rtglint.writing.trivia.read_layout`).
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from rtglint.support.records import record

if TYPE_CHECKING:
    from typing import Protocol

END_OF_FILE = "END_OF_FILE"  # the asset's key for the blank lines after the last line
NODE = "node"  # a hierarchy node's key for its ``<level> <G|P> <name>`` line
ENTRY = "entry"  # a texture entry's key for its line
_WORD = r"[^ \t]+"  # compiled on first use (re's cache): a file in its profile's layout never splits a line
WHITE = r"[ \t]*"  # what a layout's strings may hold


@record
class LineLayout:
    """How one keyword line was laid out, where it differs from the profile's layout (None:
    as the profile writes it).

    ``leading``: the blank lines before the line, each as its white space (``""`` for an
    empty one); ``indent``: the white space before its first word; ``gaps``: the white
    space between its words (one string fewer than words; kept only while the line has as
    many words); ``trailing``: the white space after its last word."""

    leading: tuple[str, ...] | None = None
    indent: str | None = None
    gaps: tuple[str, ...] | None = None
    trailing: str | None = None


Layout = dict[str, LineLayout]  # a section's layout: a line's key -> how it differs


if TYPE_CHECKING:
    class Laid(Protocol):
        """A section: what has a ``layout``."""

        layout: Layout | None


def path_key(tag: str, index: int) -> str:
    """The key of a material's ``index``-th texture path line (``TEXTURE_FILENAME``,
    ``TEXTURE_FILENAME#1``, ...)."""
    return tag if index == 0 else f"{tag}#{index}"


def spaces(text: str) -> tuple[list[str], list[str]]:
    """The words of a line and the white space around them: ``around[0]`` before the first
    word, ``around[k]`` between words ``k - 1`` and ``k``, ``around[-1]`` after the last."""
    words: list[str] = []
    around: list[str] = []
    end = 0
    for match in re.finditer(_WORD, text):
        around.append(text[end : match.start()])
        words.append(match.group())
        end = match.end()
    around.append(text[end:])
    return words, around


def laid_out(text: str, kept: LineLayout) -> str:
    """The line ``text`` (as the profile writes it) with the white space ``kept``."""
    if kept.indent is None and kept.gaps is None and kept.trailing is None:
        return text
    words, around = spaces(text)
    if not words:
        return text
    if kept.indent is not None:
        around[0] = kept.indent
    if kept.gaps is not None and len(kept.gaps) == len(words) - 1:
        around[1:-1] = kept.gaps
    if kept.trailing is not None:
        around[-1] = kept.trailing
    return "".join(part for pair in zip(around, words, strict=False) for part in pair) + around[-1]


def line_layout(read: str, written: str, leading: tuple[str, ...], blanks: int) -> LineLayout | None:
    """How the line ``read`` (with the blank lines ``leading`` before it) differs from the
    line ``written`` (with ``blanks`` empty lines before it), None when it does not. A
    line whose first word is not the written line's (another line of the same key: a
    broken file) keeps nothing but its blank lines."""
    kept_leading = None if len(leading) == blanks and not any(leading) else leading
    if read == written:
        return None if kept_leading is None else LineLayout(leading=kept_leading)
    read_words, read_around = spaces(read)
    words, around = spaces(written)
    if not read_words or not words or read_words[0] != words[0]:
        return None if kept_leading is None else LineLayout(leading=kept_leading)
    indent = read_around[0] if read_around[0] != around[0] else None
    trailing = read_around[-1] if read_around[-1] != around[-1] else None
    gaps = None
    if len(read_around) == len(around) and read_around[1:-1] != around[1:-1]:
        gaps = tuple(read_around[1:-1])
    if kept_leading is None and indent is None and gaps is None and trailing is None:
        return None
    return LineLayout(kept_leading, indent, gaps, trailing)


def layout_faults(layout: Layout | None, where: str) -> list[str]:
    """What is wrong with a section's layout set by hand: white space that is not spaces
    and TABs (a layout never changes what the file says)."""
    if not layout:
        return []
    out = []
    for key, kept in layout.items():
        if not isinstance(kept, LineLayout):
            out.append(f"{where}'s layout of {key!r} is a {type(kept).__name__}, not a LineLayout")
            continue
        texts = [*(kept.leading or ()), kept.indent or "", *(kept.gaps or ()), kept.trailing or ""]
        if not all(re.fullmatch(WHITE, text) for text in texts):
            out.append(f"{where}'s layout of {key!r} holds more than spaces and TABs")
    return out
