"""The AnimRTG stream model (rtglint.model.document.Stream, built by rtglint.parse.stream_columns):
columns, the tokens read back for a finding, and the stream rules against a plain
line-by-line reading of the same text (each line's tokens and their spans), on seeded random
streams with every defect the rules look for."""

from __future__ import annotations

import math
import random
import re
from collections import Counter
from collections.abc import Iterator

import numpy as np
import pytest

from rtglint.model.document import Document
from rtglint.parse.builder import parse_document
from rtglint.reading.dialect import Dialect
from rtglint.reading.findings import Finding, Related
from rtglint.reading.source import SourceText, Span
from rtglint.rules.animation import CHANNELS, stream_frame_range
from rtglint.rules.registry import RuleContext, get
from rtglint.support import tuning

TOKEN = re.compile(r"[^ \t\r\n]+")
KNOWN = sorted(CHANNELS)
ODD = ["X_Rotation", "x_rotate", "Foo", "Chan_1", "_a"]


def parse(text: str) -> Document:
    return parse_document(SourceText(text, "s_1"), Dialect.ANIMRTG, None)


# --- the plain reading: every stream line with its tokens and their spans --------------------
Line = tuple[int, list[str], list[Span]]


def plain_lines(doc: Document) -> list[Line]:
    """The lines the parser took as stream lines (it reports the others), read again."""
    out = []
    bad = {issue.finding.span.line for issue in doc.issues}
    for number, text in enumerate(doc.source.text.split("\n"), start=1):
        tokens = text.split()
        if tokens and number not in bad:
            spans = [Span(number, m.start() + 1, number, m.end() + 1) for m in TOKEN.finditer(text)]
            out.append((number, tokens, spans))
    return out


def frame_text(token: str) -> str:
    return token[:-1]


def line_span(doc: Document, line: int) -> Span:
    return doc.source.line_span(line)


def plain_rtg701(doc: Document, lines: list[Line]) -> Iterator[Finding]:
    for k in range(1, len(lines)):
        (_, before, before_spans), (_, now, now_spans) = lines[k - 1], lines[k]
        earlier, later = float(before[0][:-1]), float(now[0][:-1])
        if math.isfinite(earlier) and math.isfinite(later) and later <= earlier:
            yield Finding(now_spans[0], {"label": "frame", "frame": frame_text(now[0]),
                                         "previous": frame_text(before[0])}, pointer=f"/stream/{k}",
                          related=(Related(before_spans[0], f"frame {frame_text(before[0])}"),))


def plain_rtg702(doc: Document, lines: list[Line]) -> Iterator[Finding]:
    first = set(lines[0][1][1::2])
    first_text = " ".join(dict.fromkeys(lines[0][1][1::2]))
    for k, (number, tokens, _) in enumerate(lines[1:], start=1):
        if set(tokens[1::2]) != first:
            yield Finding(line_span(doc, number), {"frame": frame_text(tokens[0]),
                                                   "channels": " ".join(dict.fromkeys(tokens[1::2])),
                                                   "first": first_text}, pointer=f"/stream/{k}",
                          related=(Related(line_span(doc, lines[0][0]), "the stream's first line"),))


def plain_rtg703(doc: Document, lines: list[Line]) -> Iterator[Finding]:
    first: dict[str, tuple[Span, int]] = {}
    using: Counter[str] = Counter()
    for k, (_, tokens, spans) in enumerate(lines):
        for name in dict.fromkeys(tokens[1::2]):
            if name not in CHANNELS:
                using[name] += 1
        for j, name in enumerate(tokens[1::2]):
            if name not in CHANNELS:
                first.setdefault(name, (spans[1 + 2 * j], k))
    for name, (span, k) in first.items():
        near = {c.lower(): c for c in CHANNELS}.get(name.lower())
        yield Finding(span, {"channel": name, "suggestion": f" (did you mean {near}?)" if near else "",
                             "count": using[name]}, pointer=f"/stream/{k}")


def plain_rtg706(doc: Document, lines: list[Line]) -> Iterator[Finding]:
    for k, (_, tokens, spans) in enumerate(lines):
        seen: dict[str, Span] = {}
        second: dict[str, Span] = {}
        times: Counter[str] = Counter(tokens[1::2])
        for j, name in enumerate(tokens[1::2]):
            if name not in seen:
                seen[name] = spans[1 + 2 * j]
            elif name not in second:
                second[name] = spans[1 + 2 * j]
        for name, span in second.items():
            count = "a second time" if times[name] == 2 else f"{times[name]:,} times"
            yield Finding(span, {"channel": name, "frame": frame_text(tokens[0]), "times": count},
                          pointer=f"/stream/{k}", related=(Related(seen[name], f"first {name}"),))


def plain_rtg604(doc: Document, lines: list[Line]) -> Iterator[Finding]:
    for k, (_, tokens, spans) in enumerate(lines):
        if not math.isfinite(float(tokens[0][:-1])):
            yield Finding(spans[0], {"value": tokens[0], "where": "a frame stamp"}, pointer=f"/stream/{k}")
        for j in range(1, len(tokens) - 1, 2):
            if not math.isfinite(float(tokens[j + 1])):
                yield Finding(spans[j + 1], {"value": tokens[j + 1],
                                             "where": f"{tokens[j]} at frame {frame_text(tokens[0])}"},
                              pointer=f"/stream/{k}")


PLAIN = {"RTG701": plain_rtg701, "RTG702": plain_rtg702, "RTG703": plain_rtg703,
         "RTG706": plain_rtg706, "RTG604": plain_rtg604}


# --- random streams -------------------------------------------------------------------------
def random_stream(seed: int) -> str:
    rng = random.Random(seed)
    channels = rng.sample(KNOWN, rng.randint(1, 4))
    frame, out = 1.0, []
    for _ in range(rng.randint(1, 60)):
        names = list(channels)
        roll = rng.random()
        if roll < 0.08:
            names.append(rng.choice(KNOWN + ODD))  # added (or repeated) channel
        elif roll < 0.14 and len(names) > 1:
            names.pop(rng.randrange(len(names)))  # a missing channel
        elif roll < 0.2:
            rng.shuffle(names)  # the same set in another order
        elif roll < 0.25:
            names[rng.randrange(len(names))] = rng.choice(ODD)
        values = [rng.choice(["nan", "inf", "-Infinity", "1e400"]) if rng.random() < 0.04
                  else f"{rng.uniform(-50, 50):g}" for _ in names]
        frame += rng.choice([1.0, 1.0, 1.0, 2.0, 0.5, -1.0, 0.0])
        stamp = "9" * 400 + ".0" if rng.random() < 0.02 else f"{frame:06.1f}"
        sep = rng.choice([" ", " ", "\t", "  "])
        out.append(f"{stamp}:" + "".join(f"{sep}{n}{sep}{v}" for n, v in zip(names, values, strict=True)))
        if rng.random() < 0.05:
            out.append(rng.choice(["", "   ", "bad line", "0001.0 X_Rotate 1", "OBJECT x"]))
    return "\n".join(out) + "\n"


@pytest.mark.parametrize("seed", range(60))
def test_stream_rules_find_what_a_plain_reading_of_the_lines_finds(seed: int,
                                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(tuning, "STREAM_LINES_AT_ONCE", 1 + seed % 7)  # lines converted several times
    doc = parse(random_stream(seed))
    lines = plain_lines(doc)
    assert doc.stream is not None and len(doc.stream) == len(lines)
    context = RuleContext(dialect=Dialect.ANIMRTG, profile=None)
    for code, plain in PLAIN.items():
        rule = get(code)
        assert rule is not None and rule.check is not None
        assert list(rule.check(doc, context)) == (list(plain(doc, lines)) if lines else []), code


def test_the_columns_and_the_tokens_read_back() -> None:
    doc = parse("0001.0: X_Rotate 1.5 Y_Rotate nan\n\n  0003.0:\tQ 2\nbad\n0004.0: Y_Rotate -1 X_Rotate 3 Q 4\n")
    stream = doc.stream
    assert stream is not None and len(stream) == 3
    assert stream.lines.tolist() == [1, 3, 5]
    assert stream.frames.tolist() == [1.0, 3.0, 4.0]
    assert stream.start.tolist() == [0, 2, 3, 6]
    assert stream.names == ("X_Rotate", "Y_Rotate", "Q")  # in the order they first appear
    assert stream.channels.tolist() == [0, 1, 2, 1, 0, 2]
    assert stream.values[[0, 2, 3, 4, 5]].tolist() == [1.5, 2.0, -1.0, 3.0, 4.0]
    assert np.isnan(stream.values[1])
    assert stream.line_channels(2) == ["Y_Rotate", "X_Rotate", "Q"]
    frame = stream.frame(1, doc.source)
    assert (frame.text, frame.value, frame.span) == ("0003.0:", 3.0, Span(3, 3, 3, 10))
    word = stream.channel(1, 0, doc.source)
    assert (word.text, word.span) == ("Q", Span(3, 11, 3, 12))
    value = stream.value(2, 1, doc.source)
    assert (value.text, value.value, value.span) == ("3", 3.0, Span(5, 30, 5, 31))
    assert stream.spans(0, doc.source)[4] == Span(1, 31, 1, 34)
    assert stream.pointer(2) == "/stream/2"


def test_a_file_of_other_dialects_has_no_stream_and_a_stream_of_bad_lines_an_empty_one() -> None:
    rtg = parse_document(SourceText("HEADER_TITLE x\n", "a.rtg"), Dialect.RTG20, None)
    assert rtg.stream is None
    empty = parse("bad\nworse\n")
    assert empty.stream is not None and len(empty.stream) == 0 and not empty.stream
    assert stream_frame_range(empty) is None


def test_a_long_stream_is_held_in_arrays_not_records_per_line() -> None:
    doc = parse("".join(f"{k:06.1f}: X_Rotate {k * 0.5:g} Y_Rotate 1 Z_Rotate 2\n" for k in range(1, 20001)))
    stream = doc.stream
    assert stream is not None and len(stream) == 20000
    held = sum(getattr(stream, name).nbytes for name in ("lines", "frames", "start", "channels", "values"))
    assert held < 20000 * 64  # (the records per line it replaces took about 2 KB a line)
    frame_range = stream_frame_range(doc)
    assert frame_range is not None and (frame_range.first, frame_range.last, frame_range.frames) == (1.0, 20000.0, 20000)
