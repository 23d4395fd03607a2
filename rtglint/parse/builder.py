"""Build the :class:`~rtglint.model.document.Document` from the parse: no Lark type passes
this module. Tokens become model records with spans; the rows of each list are handed to
:class:`rtglint.parse.rows.routes.DocumentLists`, which sends each on its route to its
decoders; numbers that do not fit become RTG106 issues."""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator, Sequence
from typing import TypeVar

from lark import Token, Tree

from rtglint.model.document import (
    AnimationList,
    Count,
    CounterLine,
    Document,
    FlagLine,
    Frame,
    FrameRecord,
    HeaderLine,
    HierarchyList,
    HierarchyNode,
    Joined,
    Material,
    MaterialList,
    MaterialProperty,
    ObjectCounter,
    ObjectSection,
    PolygonSection,
    Real,
    RowCut,
    RowList,
    SelectionLine,
    TextureEntry,
    TexturePath,
    TextureTable,
    TransformLine,
    UsesMaterial,
    Word,
)
from rtglint.model.rows import PolygonList, RowTable
from rtglint.parse.grammars import row_pattern
from rtglint.parse.recovery import ParseResult, parse_text, token_span
from rtglint.parse.rows.numbers import INT32_MAX
from rtglint.parse.rows.pieces import RowCheck, RowPiece, Waiting
from rtglint.parse.rows.routes import DocumentLists
from rtglint.parse.stream_columns import StreamColumns
from rtglint.parse.whole_sections import (
    BLOCK,
    SECTION_BLOCKS,
    ListText,
    ObjectText,
    SectionText,
    UsesText,
    take_objects,
    take_section,
)
from rtglint.reading.dialect import Dialect, Profile
from rtglint.reading.findings import Finding, Issue, pointer
from rtglint.reading.source import SourceText, Span
from rtglint.support.records import record

T = TypeVar("T")
_NUMBER = re.compile(r"[^ \t\r\n]+")
_LIST_TAG = {"vertex_list": "VERTEX", "normal_list": "NORMAL", "texcoord_list": "TEXCOORD",
             "color_list": "COLOR", "polygon_list": "POLYGON"}
_ROW_TERMINAL = {"vertex_list": "VEC3_ROW", "normal_list": "VEC3_ROW", "texcoord_list": "VEC2_ROW",
                 "color_list": "COLOR_ROW", "polygon_list": "POLYGON_ROW"}


def parse_document(source: SourceText, dialect: Dialect, profile: Profile | None, *,
                   exact: bool = False) -> Document:
    """Parse ``source`` as ``dialect`` and build its document; never raises on bad input.
    With ``exact`` every row value is float64 (the Python API's precision); otherwise
    VERTEX and TEXCOORD values are float32 where the bulk decoders read them (the linter's)."""
    result = parse_text(source, dialect)
    if source.elided is not None and result.issues:  # an elided text parses whole when anything is off
        return parse_document(source.whole(), dialect, profile, exact=exact)
    document = _Builder(source, dialect, profile, result, exact).build()
    if source.elided is not None and not source.elided.all_claimed():  # rows no list decoded
        return parse_document(source.whole(), dialect, profile, exact=exact)
    return document


@record
class _ObjectParts:
    """An object section whose lists may wait to be decoded with the document's others
    (:mod:`rtglint.parse.rows.routes`): built once their tables are there."""

    lists: dict[str, tuple[Word, Word | None, Waiting]]
    polygon: tuple[Word, Waiting] | None
    start: Word
    name: Word | None
    counters: tuple[ObjectCounter, ...]
    uses_material: UsesMaterial | None
    end: Word | None
    end_name: Word | None
    pointer: str
    index: int

    def row_list(self, kind: str) -> RowList | None:
        found = self.lists.get(kind)
        if found is None:
            return None
        tag, space, table = found
        return RowList(tag, space, _table(table, RowTable))  # type: ignore[arg-type]

    def build(self) -> ObjectSection:
        polygon = None
        if self.polygon is not None:
            polygon = PolygonSection(self.polygon[0], _table(self.polygon[1], PolygonList))  # type: ignore[arg-type]
        return ObjectSection(
            start=self.start, name=self.name, counters=self.counters, uses_material=self.uses_material,
            vertex=self.row_list("vertex_list"), color=self.row_list("color_list"),
            normal=self.row_list("normal_list"), texcoord=self.row_list("texcoord_list"),
            polygon=polygon, end=self.end, end_name=self.end_name, pointer=self.pointer, index=self.index,
        )


def _table(waiting: Waiting, kind: type[T]) -> T | RowCut:
    found = waiting.table
    assert isinstance(found, (kind, RowCut))
    return found


class _Builder:
    def __init__(self, source: SourceText, dialect: Dialect, profile: Profile | None,
                 result: ParseResult, exact: bool = False) -> None:
        self.source = source
        self.exact = exact
        self.dialect = dialect
        self.profile = profile
        self.result = result
        self.issues: list[Issue] = list(result.issues)
        self.headers: list[HeaderLine] = []
        self.counters: list[CounterLine] = []
        self.flags: list[FlagLine] = []
        self.selections: list[SelectionLine] = []
        self.material_lists: list[MaterialList] = []
        self.hierarchy_lists: list[HierarchyList] = []
        self.objects: list[_ObjectParts] = []  # sections waiting for their lists' tables
        self.lists = DocumentLists()
        self.checks: dict[tuple[str, str], RowCheck] = {}
        self.texture_tables: list[TextureTable] = []
        self.animation_lists: list[AnimationList] = []
        self.stream = StreamColumns() if dialect is Dialect.ANIMRTG else None
        self.flag_map: dict[str, FlagLine] = {}

    # -- tokens ---------------------------------------------------------------------------
    def missing(self, token: Token | None) -> bool:
        return token is None or id(token) in self.result.synthetic or token == ""

    def word(self, token: Token | None) -> Word | None:
        if self.missing(token):
            return None
        assert token is not None
        return Word(str(token), token_span(token))

    def count(self, token: Token | None) -> Count | None:
        return self.count_of(self.word(token))

    def count_of(self, word: Word | None) -> Count | None:
        if word is None:
            return None
        text = word.text
        value: int | None = int(text)
        if value is not None and abs(value) > INT32_MAX:
            self.issues.append(Issue("RTG106", Finding(word.span, {
                "what": f"{text} does not fit in a 32-bit integer"})))
            value = None
        return Count(text, value, word.span)

    def reals(self, token: Token | None) -> tuple[Real, ...]:
        """The numbers of a VEC3/VEC4/MAT16/REAL token, each with its own span."""
        return self.reals_of(self.word(token))

    @staticmethod
    def reals_of(word: Word | None) -> tuple[Real, ...]:
        """The numbers of a VEC3/VEC4/MAT16/REAL word, each with its own span."""
        if word is None:
            return ()
        text = word.text
        first_line = word.span.line
        first_column = word.span.column
        out: list[Real] = []
        for match in _NUMBER.finditer(text):
            newline = text.rfind("\n", 0, match.start())
            if newline < 0:
                line, column = first_line, first_column + match.start()
            else:
                line = first_line + text.count("\n", 0, match.start())
                column = match.start() - newline
            width = len(match.group())
            out.append(Real(match.group(), float(match.group()), Span(line, column, line, column + width)))
        return tuple(out)

    # -- tree walking ---------------------------------------------------------------------
    @staticmethod
    def tokens(tree: Tree, *types: str) -> list[Token]:
        return [c for c in tree.children if isinstance(c, Token) and c.type in types]

    @staticmethod
    def first(tree: Tree, *types: str) -> Token | None:
        for child in tree.children:
            if isinstance(child, Token) and child.type in types:
                return child
        return None

    def section_text(self, tree: Tree) -> SectionText:
        """What the parser read of a section of the preamble's kind, a material list or a
        hierarchy list (or a line or part of one), as a whole read makes it."""
        head: Word | None = None
        words: dict[str, Word] = {}
        parts: list[SectionText] = []
        for k, child in enumerate(tree.children):
            if isinstance(child, Tree):
                parts.append(self.section_text(child))
                continue
            if not k:
                head = Word(str(child), token_span(child))
            word = self.word(child)
            if word is not None:
                words.setdefault(child.type, word)
        return SectionText(str(tree.data), head, words, tuple(parts))

    @staticmethod
    def subtrees(tree: Tree) -> Iterator[Tree]:
        for child in tree.children:
            if isinstance(child, Tree):
                yield child

    def build(self) -> Document:
        sections: dict[str, Callable[[SectionText], None]] = {
            "preamble": self.preamble,
            "material_list": self.material_list,
            "hierarchy_list": self.hierarchy_list,
        }
        handlers: dict[str, Callable[[Tree], None]] = {
            "object_section": self.object_section,
            "texture_table": self.texture_table,
            "animation_list": self.animation_list,
        }
        for tree in self.result.trees:
            if self.dialect is Dialect.ANIMRTG:
                self.stream_lines(tree)
                continue
            for section in tree.children:
                if isinstance(section, Tree):
                    kind = str(section.data)
                    handler = handlers.get(kind)
                    if handler is not None:
                        handler(section)
                    elif kind in sections:
                        sections[kind](self.section_text(section))
                elif section.type == BLOCK:  # objects read whole (rtglint.parse.whole_sections)
                    for text in take_objects(section):
                        self.object_text(text)
                elif section.type in SECTION_BLOCKS:  # a section read whole, the same way
                    read = take_section(section)
                    sections[read.kind](read)
        self.lists.decode()
        objects = tuple(parts.build() for parts in self.objects)
        decoded_together = {
            name: tuple(Joined(whole, tuple(objects[p.owner] for p in lists), starts)
                        for whole, lists, starts in joined)
            for name, joined in self.lists.joined.items()
        }
        return Document(
            decoded_together=decoded_together,
            dialect=self.dialect,
            profile=self.profile,
            source=self.source,
            headers=tuple(self.headers),
            counters=tuple(self.counters),
            flags=tuple(self.flags),
            selections=tuple(self.selections),
            material_lists=tuple(self.material_lists),
            hierarchy_lists=tuple(self.hierarchy_lists),
            objects=objects,
            texture_tables=tuple(self.texture_tables),
            animation_lists=tuple(self.animation_lists),
            stream=self.stream.build() if self.stream is not None else None,
            issues=tuple(self.issues),
            flag_map=self.flag_map,
        )

    # -- preamble -------------------------------------------------------------------------
    def preamble(self, section: SectionText) -> None:
        for line in section.parts:
            kind, tag, words = line.kind, line.head, line.words
            assert tag is not None
            if kind == "header_line":
                self.headers.append(HeaderLine(tag, words.get("TEXT")))
            elif kind == "counter_line":
                value = self.count_of(words.get("INT"))
                if value is not None:
                    self.counters.append(CounterLine(tag, value))
            elif kind == "flag_line":
                flag = FlagLine(tag, words.get("NAME"))
                self.flags.append(flag)
                self.flag_map.setdefault(tag.text, flag)
            elif kind == "selection_line":
                self.selections.append(SelectionLine(tag, words.get("NAME")))

    # -- materials ------------------------------------------------------------------------
    def material_list(self, section: SectionText) -> None:
        base = pointer("materials") if not self.material_lists else pointer("material_lists", len(self.material_lists))
        words = section.words
        materials = tuple(self.material(m, f"{base}/{i}") for i, m in enumerate(section.parts))
        self.material_lists.append(MaterialList(
            tag=words.get("MATERIAL_LIST") or Word("MATERIAL_LIST", Span.point(1)),
            count=self.count_of(words.get("INT")),
            materials=materials,
            end=words.get("END_MATERIAL_LIST"),
            pointer=base,
        ))

    def material(self, section: SectionText, path: str) -> Material:
        name: Word | None = None
        texture_name: Word | None = None
        properties: list[MaterialProperty] = []
        paths: list[TexturePath] = []
        for line in section.parts:
            kind, tag, words = line.kind, line.head, line.words
            assert tag is not None
            if kind == "material_name":
                name = name or words.get("NAME")
            elif kind == "material_property":
                properties.append(MaterialProperty(tag, self.reals_of(words.get("VEC3") or words.get("REAL"))))
            elif kind == "texture_name":
                texture_name = words.get("NAME")
            elif kind == "texture_path":
                found = words.get("PATH")
                if found is not None:
                    channel = words.get("NAME") if tag.text == "FILENAME" else None
                    paths.append(TexturePath(tag, channel, found))
        material_tag = section.head
        assert material_tag is not None
        index = self.count_of(section.words.get("INT")) or Count("", None, material_tag.span)
        return Material(material_tag, index, name, tuple(properties), texture_name, tuple(paths), path)

    # -- hierarchy ------------------------------------------------------------------------
    def transforms(self, lines: Sequence[SectionText]) -> tuple[TransformLine, ...]:
        out = []
        for line in lines:
            tag, words = line.head, line.words
            assert tag is not None
            out.append(TransformLine(tag, self.reals_of(words.get("VEC3") or words.get("VEC4") or words.get("MAT16"))))
        return tuple(out)

    def hierarchy_list(self, section: SectionText) -> None:
        base = pointer("hierarchy") if not self.hierarchy_lists else pointer("hierarchy_lists", len(self.hierarchy_lists))
        nodes = []
        for i, node in enumerate(section.parts):
            words = node.words
            level = self.count_of(words.get("INT"))
            kind = words.get("NODE_KIND")
            name = words.get("NAME")
            if level is None or kind is None or name is None:
                continue
            nodes.append(HierarchyNode(level, kind, name, self.transforms(node.parts), f"{base}/nodes/{i}"))
        words = section.words
        self.hierarchy_lists.append(HierarchyList(
            tag=words.get("HIERARCHY_LIST") or Word("HIERARCHY_LIST", Span.point(1)),
            info_level=words.get("INFO_LEVEL"),
            top_level_count=self.count_of(words.get("INT")),
            descriptor=words.get("TOP_LEVEL"),
            nodes=tuple(nodes),
            end=words.get("END_HIERARCHY_LIST"),
            pointer=base,
        ))

    # -- objects --------------------------------------------------------------------------
    def object_counter(self, word: Word) -> ObjectCounter:
        text = word.text
        value: int | None = int(text[1:])
        if value is not None and value > INT32_MAX:
            self.issues.append(Issue("RTG106", Finding(word.span, {
                "what": f"the counter {text} does not fit in a 32-bit integer"})))
            value = None
        return ObjectCounter(text[0], value, word.span, text)

    def object_section(self, tree: Tree) -> None:
        """An object the parser read token by token: its words and rows, then the section."""
        start = self.first(tree, "OBJECT_START")
        assert start is not None
        uses: UsesText | None = None
        lists: list[ListText] = []
        end_tag: Word | None = None
        end_name: Word | None = None
        for child in self.subtrees(tree):
            kind = str(child.data)
            if kind == "uses_material":
                tag = child.children[0]
                assert isinstance(tag, Token)
                uses = UsesText(Word(str(tag), token_span(tag)), self.word(self.first(child, "INT")),
                                self.word(self.first(child, "NAME")))
            elif kind == "object_end":
                end_tag = self.word(self.first(child, "OBJECT_END"))
                end_name = self.word(self.first(child, "NAME"))
            elif kind in _ROW_TERMINAL:
                tag = child.children[0]
                assert isinstance(tag, Token)
                lists.append(ListText(kind, Word(str(tag), token_span(tag)),
                                      self.word(self.first(child, "SPACE_WORD")), tuple(self.pieces(child))))
        self.object_text(ObjectText(
            start=Word(str(start), token_span(start)),
            name=self.word(self.first(tree, "NAME")),
            counters=tuple(Word(str(t), token_span(t)) for t in self.tokens(tree, "COUNTER")),
            uses=uses,
            lists=tuple(lists),
            end=end_tag,
            end_name=end_name,
        ))

    def object_text(self, text: ObjectText) -> None:
        """An object section from its words and rows (read whole or token by token)."""
        index = len(self.objects)
        path = pointer("objects", index)
        lists: dict[str, tuple[Word, Word | None, Waiting]] = {}
        polygon: tuple[Word, Waiting] | None = None
        counters_on = self.flag_on("SHOW_INDEX_COUNTERS")
        for listed in text.lists:
            kind, tag, pieces = listed.kind, listed.tag, listed.pieces
            if kind == "polygon_list":
                if polygon is not None:
                    self.duplicate_list(tag, polygon[0], path)
                    continue
                check = self.row_check(kind, tag.text)
                polygon = (tag, self.lists.add("POLYGON", pieces, check, counters_on, index))
                continue
            if kind in lists:
                self.duplicate_list(tag, lists[kind][0], path)
                continue
            check = self.row_check(kind, tag.text)
            lists[kind] = (tag, listed.space, self.lists.add(_LIST_TAG[kind], pieces, check, counters_on, index))
        uses = None
        if text.uses is not None:
            uses = UsesMaterial(text.uses.tag, self.count_of(text.uses.index), text.uses.name)
        self.objects.append(_ObjectParts(
            lists=lists,
            polygon=polygon,
            start=text.start,
            name=text.name,
            counters=tuple(self.object_counter(w) for w in text.counters),
            uses_material=uses,
            end=text.end,
            end_name=text.end_name,
            pointer=path,
            index=index,
        ))

    def row_check(self, kind: str, tag: str) -> RowCheck:
        """What the rows of a ``kind`` list must look like (one per kind and tag: the same
        for every object)."""
        check = self.checks.get((kind, tag))
        if check is None:
            pattern = row_pattern(self.dialect, _ROW_TERMINAL[kind])
            check = self.checks[(kind, tag)] = RowCheck(tag, pattern, self.dialect, self.source,
                                                        self.issues.append, self.exact)
        return check

    def duplicate_list(self, tag: Word, first: Word, path: str) -> None:
        from rtglint.reading.findings import Related

        self.issues.append(Issue("RTG105", Finding(
            tag.span, {"what": f"the {tag.text} list of this object"}, pointer=path,
            related=(Related(first.span, f"first {first.text} list"),))))

    def pieces(self, tree: Tree) -> list[RowPiece]:
        out = []
        for child in tree.children:
            if isinstance(child, Token) and child.type == "ROWS":
                if str(child):  # rows lexed by the regular expression carry their text
                    out.append(RowPiece(str(child), child.line or 1))
                else:
                    out.append(RowPiece(self.source.text, child.line or 1, False,
                                        child.start_pos or 0, child.end_pos or 0))
            elif isinstance(child, Token) and child.type == "BAD_ROW":
                out.append(RowPiece("", child.line or 1, bad=True))
        return out

    def flag_on(self, name: str) -> bool:
        flag = self.flag_map.get(name)
        return flag is not None and flag.on

    # -- texture table --------------------------------------------------------------------
    def texture_table(self, tree: Tree) -> None:
        base = pointer("texture_table") if not self.texture_tables else pointer("texture_tables", len(self.texture_tables))
        names = self.tokens(tree, "NAME")
        ints = self.tokens(tree, "INT")
        entries = []
        for i, entry in enumerate(self.subtrees(tree)):
            numbers = self.tokens(entry, "INT")
            counted = len(numbers) == 4
            values = [self.count(t) for t in numbers]
            if len(values) < 3 or any(v is None for v in values):
                continue
            fmt = self.word(self.first(entry, "PIXEL_FORMAT"))
            shader = self.word(self.first(entry, "NAME"))
            if fmt is None or shader is None:
                continue
            offset = 1 if counted else 0
            entries.append(TextureEntry(
                index=values[0] if counted else None,
                pixel_format=fmt,
                x_res=values[offset],  # type: ignore[arg-type]
                y_res=values[offset + 1],  # type: ignore[arg-type]
                shader=shader,
                byte_size=values[offset + 2],  # type: ignore[arg-type]
                pointer=f"{base}/entries/{i}",
            ))
        tag = self.first(tree, "TEXTURE_TABLE")
        if tag is None:
            return
        tag_word = Word(str(tag), token_span(tag))
        bin_name = self.word(names[0] if names else None) or Word("", tag_word.span)
        # A value missing from the first line (RTG101 reported) is kept as unknown.
        count = self.count(ints[0] if ints else None) or Count("", None, tag_word.span)
        header = self.count(ints[1] if len(ints) > 1 else None) or Count("", None, tag_word.span)
        self.texture_tables.append(TextureTable(
            tag=tag_word,
            bin_name=bin_name,
            count=count,
            header_bytes=header,
            entries=tuple(entries),
            end=self.word(self.first(tree, "END_TEXTURE_TABLE")),
            end_name=self.word(names[1] if len(names) > 1 else None),
            pointer=base,
        ))

    # -- animation ------------------------------------------------------------------------
    def animation_list(self, tree: Tree) -> None:
        base = pointer("animation") if not self.animation_lists else pointer("animation_lists", len(self.animation_lists))
        frames = []
        for i, frame in enumerate(self.subtrees(tree)):
            frame_path = f"{base}/frames/{i}"
            records = []
            for j, entry in enumerate(self.subtrees(frame)):
                kind = str(entry.data)
                name = None if kind == "bare_record" else self.word(self.first(entry, "NAME"))
                records.append(FrameRecord(name, self.transforms([self.section_text(t) for t in self.subtrees(entry)]),
                                           f"{frame_path}/records/{j}"))
            tag = frame.children[0]
            assert isinstance(tag, Token)
            numbers = self.reals(self.first(frame, "REAL"))
            frames.append(Frame(Word(str(tag), token_span(tag)), numbers[0] if numbers else None,
                                tuple(records), frame_path))
        tag = self.first(tree, "ANIMATION_LIST")
        self.animation_lists.append(AnimationList(
            tag=self.word(tag) or Word("ANIMATION_LIST", Span.point(1)),
            frames=tuple(frames),
            end=self.word(self.first(tree, "END_ANIMATION_LIST")),
            pointer=base,
        ))

    # -- AnimRTG --------------------------------------------------------------------------
    def stream_lines(self, tree: Tree) -> None:
        """The lines of a stream: ``0001.0: X_Rotate 1.58 Y_Rotate 0.928``."""
        check = RowCheck("STREAM", row_pattern(self.dialect, "STREAM_LINE"), self.dialect,
                         self.source, self.issues.append)
        assert self.stream is not None
        add = self.stream.add
        for piece in self.pieces(tree):
            if piece.bad:
                continue
            for line, tokens in check.rows(piece):
                if tokens is not None:
                    add(line, tokens)
