"""Which RTG dialect and exporter profile a text is written in, decided from its content.

The decision table is the catalog's ("Decisions where the manual is silent"): first match wins.
File names decide nothing: AnimRTG streams have no extension.
"""

from __future__ import annotations

import re
from enum import StrEnum


class Dialect(StrEnum):
    RTG18 = "rtg18"
    RTG20 = "rtg20"
    ANIMRTG = "animrtg"


class Profile(StrEnum):
    MAYA = "maya"
    POWERANIMATOR = "poweranimator"


# `0001.0: X_Rotate 1.58 ...` as the first non-blank line.
_STREAM_LINE = re.compile(r"[ \t]*[+-]?\d+(?:\.\d*)?:[ \t]+[A-Za-z_][A-Za-z0-9_]*[ \t]+\S")
_RTG20_MARK = re.compile(
    r"^[ \t]*(?:OUTPUT_MATERIALS|OUTPUT_ANIMATION|MATERIAL_LIST)\b|^[ \t]*HEADER_VERSION[ \t]+4\.04\b",
    re.MULTILINE,
)
_RTG18_MARK = re.compile(r"^[ \t]*(?:HEADER_DATE|TEXTURE_MODE|TEXTURE_TABLE)\b", re.MULTILINE)
_OBJECT_START = re.compile(r"^[ \t]*OBJECT_START\b", re.MULTILINE)
_MAYA_VERSION = re.compile(r"^[ \t]*HEADER_VERSION[ \t]+4\.04\b", re.MULTILINE)
_MAYA_TITLE = re.compile(
    r"^[ \t]*HEADER_TITLE[ \t]+Alias(?:\|Wavefront)?[ \t]+Rtg[ \t]+Output[ \t]*\r?$", re.MULTILINE
)
_FIRST_WORD = re.compile(r"\S")


def _preamble(text: str) -> str:
    """The part of the file before its first object: headers, counters and flags live there."""
    limit = min(len(text), 1 << 20)
    # the first OBJECT_START line: found by the word, then matched at its line's start (a
    # search of the multi-line pattern tries it at every character of the preamble)
    at = text.find("OBJECT_START", 0, limit)
    while at >= 0:
        line_start = text.rfind("\n", 0, at) + 1
        if _OBJECT_START.match(text, line_start, limit):
            return text[:line_start]
        at = text.find("OBJECT_START", at + 1, limit)
    return text[:limit]


def sniff_dialect(text: str) -> Dialect | None:
    """The dialect of ``text``, or None when nothing marks one (RTG004)."""
    first = _FIRST_WORD.search(text, 0, min(len(text), 1 << 16))
    if first:
        line_start = text.rfind("\n", 0, first.start()) + 1
        if _STREAM_LINE.match(text, line_start, min(len(text), first.start() + 4096)):
            return Dialect.ANIMRTG
    head = _preamble(text)
    if _RTG20_MARK.search(head):
        return Dialect.RTG20
    if _RTG18_MARK.search(head):
        return Dialect.RTG18
    if len(head) < len(text):  # sections after the preamble can still decide
        if _RTG20_MARK.search(text):
            return Dialect.RTG20
        if _RTG18_MARK.search(text):
            return Dialect.RTG18
    return None


def sniff_profile(text: str, dialect: Dialect) -> Profile | None:
    """The exporter profile of an rtg20 text; rtg18 and animrtg have none."""
    if dialect is not Dialect.RTG20:
        return None
    head = _preamble(text)
    if _MAYA_VERSION.search(head) or _MAYA_TITLE.search(head):
        return Profile.MAYA
    return Profile.POWERANIMATOR
