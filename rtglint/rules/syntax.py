"""RTG1xx: syntax. Found by the parser (rtglint.parse) against the dialect's grammar and
attached to the document as issues; registered here with their documentation."""

from collections.abc import Iterator

from rtglint.model.document import Document, Word
from rtglint.reading.dialect import Dialect
from rtglint.reading.findings import Edit, Finding, Fix, Related, pointer
from rtglint.rules.registry import RuleContext, Severity, engine_code, rule

engine_code(
    "RTG101", "syntax-error", Severity.ERROR, "{message}",
    summary="An unexpected token or character; the message names what was expected.",
    why="""
    The grammar of the dialect (`grammar/<dialect>.lark`) says what may stand where. A line
    that does not fit it is read differently, or not at all, by every reader. After a
    syntax error rtglint skips the line and resumes, so one run reports all it can.
    """,
    bad="VERTEX world\n  0.1 0.2\n",
    good="VERTEX world\n  0.1 0.2 0.3\n",
    module=__name__,
)
engine_code(
    "RTG102", "unexpected-end-of-file", Severity.ERROR, "the file ends inside {section}{expected}",
    summary="The file ends inside a section (missing END_… / OBJECT_END, truncated list).",
    why="""
    A truncated file (an interrupted export or copy) loses its last objects silently in
    readers that stop at the end of the file. The open section's start is given as a
    related location.
    """,
    bad="OBJECT_START box v8 p6\nVERTEX world\n  0 0 0\n(end of file)",
    good="OBJECT_START box v8 p6\n...\nOBJECT_END box",
    module=__name__,
)
@rule(
    "RTG103", "end-name-mismatch", Severity.ERROR, "{tag} names '{end}' but the section opened as '{start}'",
    summary="OBJECT_END or END_TEXTURE_TABLE names another name than its start line.",
    bad="OBJECT_START box v8 p6\n...\nOBJECT_END lid",
    good="OBJECT_START box v8 p6\n...\nOBJECT_END box",
    dialects=(Dialect.RTG18, Dialect.RTG20),
    fix="safe",
)
def end_name_mismatch(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    The manual says the object data ends with OBJECT_END and the name of the object as it
    appeared on the start line, and END_TEXTURE_TABLE with the name of the `.bin` file. A
    different name means sections were spliced by hand or a file was cut and pasted
    together. A nameless Maya `OBJECT_END` is fine. `--fix` writes the start line's name
    on the END line (readers use the start line's).
    """
    for obj in doc.objects:
        if obj.end_name is not None and obj.name is not None and obj.end_name.text != obj.name.text:
            yield Finding(obj.end_name.span, {"tag": "OBJECT_END", "end": obj.end_name.text,
                                              "start": obj.name.text}, pointer=obj.pointer,
                          related=(Related(obj.name.span, "OBJECT_START names it here"),),
                          fix=_rename("OBJECT_END", obj.end_name, obj.name.text))
    for table in doc.texture_tables:
        if table.end_name is not None and table.end_name.text != table.bin_name.text:
            yield Finding(table.end_name.span, {"tag": "END_TEXTURE_TABLE", "end": table.end_name.text,
                                                "start": table.bin_name.text}, pointer=table.pointer,
                          related=(Related(table.bin_name.span, "TEXTURE_TABLE names it here"),),
                          fix=_rename("END_TEXTURE_TABLE", table.end_name, table.bin_name.text))


def _rename(tag: str, end_name: Word, name: str) -> Fix:
    return Fix.safe(f"name {name} on {tag}", (Edit(end_name.span, name),))


@rule(
    "RTG105", "duplicate-section", Severity.ERROR, "{what} occurs a second time",
    summary="A section, flag or header line that may occur once occurs twice.",
    bad="OUTPUT_VERT_NORMS on\nOUTPUT_VERT_NORMS off",
    good="OUTPUT_VERT_NORMS on",
    dialects=(Dialect.RTG18, Dialect.RTG20),
)
def duplicate_section(doc: Document, ctx: RuleContext) -> Iterator[Finding]:
    """
    Readers keep the first or the last occurrence of a line or section they meet twice, so
    two copies of a flag, a header line or a list mean two readers see two different files.
    The first occurrence is given as related. (A list written twice inside one object is
    found by the parser and reported with the same code.)
    """
    # (kind, the word that names it, where a second one points): the pointer of a line is
    # made only for a second occurrence
    lines: list[tuple[str, Word, str | None]] = []
    lines += [("header", h.tag, None) for h in doc.headers]
    lines += [("counters", c.tag, None) for c in doc.counters]
    lines += [("flags", f.name, None) for f in doc.flags]
    lines += [("selections", s.tag, None) for s in doc.selections]
    lines += [("MATERIAL_LIST", m.tag, m.pointer) for m in doc.material_lists]
    lines += [("HIERARCHY_LIST", h.tag, h.pointer) for h in doc.hierarchy_lists]
    lines += [("TEXTURE_TABLE", t.tag, t.pointer) for t in doc.texture_tables]
    lines += [("ANIMATION_LIST", a.tag, a.pointer) for a in doc.animation_lists]
    seen: dict[tuple[str, str], Word] = {}
    for kind, word, where in lines:
        key = (kind, word.text if where is None else "")
        first = seen.get(key)
        if first is None:
            seen[key] = word
            continue
        what = kind if where is not None else f"the {_LINE_KINDS[kind]} {word.text}"
        yield Finding(word.span, {"what": what}, pointer=where or pointer(kind, word.text),
                      related=(Related(first.span, "first occurrence"),))


_LINE_KINDS = {"header": "header line", "counters": "counter", "flags": "flag", "selections": "selection"}


engine_code(
    "RTG104", "unknown-tag", Severity.ERROR, "unknown tag {tag}{suggestion}",
    summary="A tag no dialect knows where a tag is expected; the nearest known tag is suggested.",
    why="""
    Readers dispatch on tags; an unknown one is skipped or stops the reader. Most are
    misspellings. Note that the format's own spelling is `EMMISION` (sic): the Java loader
    that tests `EMISSION` never reads emission. The lines of data that follow an unknown
    tag are skipped without further findings. When exactly one known tag is close to it,
    `--unsafe-fixes` writes that one (unsafe: the word may be something else entirely).
    """,
    bad="    EMISSION 0.000000 0.000000 0.000000",
    good="    EMMISION 0.000000 0.000000 0.000000",
    module=__name__,
    dialects=(Dialect.RTG18, Dialect.RTG20),
    fix="unsafe",
)
engine_code(
    "RTG106", "invalid-number", Severity.ERROR, "{what}",
    summary="A number that does not parse or does not fit (a counter over 2^31-1, `1.2.3`).",
    why="""
    Readers parse counts with `atoi`/`%d` into 32-bit integers and reals with `%f`. A value
    that does not parse, or a count that overflows, is read as garbage. rtglint never uses
    a count from the file to allocate memory.
    """,
    bad="OBJECT_START box v99999999999 p6",
    good="OBJECT_START box v8 p6",
    module=__name__,
)
