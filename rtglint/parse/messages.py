"""What a syntax error means, in the format's words.

Messages never repeat Lark's exception text. A table of malformed example inputs per
dialect (the idea of Lark's ``match_examples``) maps the parser state an error happens in to
a sentence that says what the line should look like; the table is indexed once per dialect.
Where no example matches, the message lists what the grammar expected, by display name.
A bad row of a bulk list is diagnosed token by token so the column points at the culprit.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from functools import cache, lru_cache

from rtglint.reading.dialect import Dialect

# Display names of terminals, for "expected …" lists.
_DISPLAY: dict[str, str] = {
    "_NL": "the end of the line",
    "$END": "the end of the file",
    "INT": "an integer",
    "REAL": "a number",
    "VEC3": "three numbers",
    "VEC4": "four numbers",
    "MAT16": "sixteen numbers",
    "NAME": "a name",
    "TEXT": "text",
    "PATH": "a path",
    "COUNTER": "a counter (v<n>, n<n>, t<n>, p<n>)",
    "HEADER_TAG": "a HEADER_ line",
    "FLAG_NAME": "a flag line (OUTPUT_…)",
    "COLOR_PROPERTY": "AMBIENT, DIFFUSE, SPECULAR or EMMISION",
    "SCALAR_PROPERTY": "SHININESS or TRANSPARENCY",
    "NAME_TAG": "NAME",
    "FILE_WORD": "file",
    "INFO_LEVEL": "H, HX, HXP or MAT4x4",
    "TOP_LEVEL": "top_level",
    "NODE_KIND": "G or P",
    "VEC3_TAG": "tran:, rot:, scal:, sPiv: or rPiv:",
    "LTM_TAG": "ltm0: … ltm3:",
    "MATRIX_TAG": "localTM: or worldTM:",
    "SPACE_WORD": "local or world",
    "ROWS": "the rows of the list",
    "ENTRIES_WORD": "entries",
    "HEADER_WORD": "(header:",
    "BYTES_WORD": "bytes)",
    "PIXEL_FORMAT": "a pixel format (RGBA)",
    "FRAME_STAMP": "a frame (0001.0:)",
    "CHANNEL": "a channel name (X_Rotate)",
}
_HIDDEN = frozenset(("BAD_ROW", "OBJECT_BLOCK", "PREAMBLE_BLOCK", "MATERIAL_BLOCK", "HIERARCHY_BLOCK"))

# Every tag of every dialect, for RTG104's suggestions and RTG407's foreign constructs.
_TAGS: dict[Dialect, frozenset[str]] = {
    Dialect.RTG18: frozenset("""
        HEADER_TITLE HEADER_VERSION HEADER_DATE NUMBER_OF_OBJECTS TEXTURE_MODE
        OUTPUT_VERT_NORMS OUTPUT_VERT_COLORS OUTPUT_TEX_COORDS OUTPUT_POLY_NORMS
        OUTPUT_HIERARCHY SHOW_INDEX_COUNTERS HIERARCHY_LIST END_HIERARCHY_LIST OBJECT_START
        OBJECT_END VERTEX COLOR NORMAL TEXCOORD POLYGON TEXTURE_TABLE END_TEXTURE_TABLE
        tran: rot: scal: sPiv: rPiv: localTM: worldTM:""".split()),
    Dialect.RTG20: frozenset("""
        HEADER_TITLE HEADER_VERSION NUMBER_OF_OBJECTS OUTPUT_VERT_NORMS OUTPUT_VERT_COLORS
        OUTPUT_TEX_COORDS OUTPUT_POLY_NORMS OUTPUT_HIERARCHY OUTPUT_LOCAL SHOW_INDEX_COUNTERS
        OUTPUT_MATERIALS OUTPUT_ANIMATION OUTPUT_ALL_NODES OUTPUT_DECOMP OUTPUT_DEGREES
        MATERIAL_LIST END_MATERIAL_LIST MATERIAL NAME AMBIENT DIFFUSE SPECULAR EMMISION
        SHININESS TRANSPARENCY TEXTURE_NAME TEXTURE_FILENAME FILENAME HIERARCHY_LIST
        END_HIERARCHY_LIST OBJECT_START OBJECT_END USES_MATERIAL VERTEX COLOR NORMAL TEXCOORD
        POLYGON ANIMATION_LIST END_ANIMATION_LIST FRAME OBJECT tran: rot: scal: sPiv: rPiv:
        ltm0: ltm1: ltm2: ltm3: localTM: worldTM:""".split()),
    Dialect.ANIMRTG: frozenset(),
}
SECTION_TAGS = frozenset(
    ("OBJECT_START", "MATERIAL_LIST", "HIERARCHY_LIST", "TEXTURE_TABLE", "ANIMATION_LIST")
)
_TAG_WORD = re.compile(r"[A-Z][A-Z0-9_]+|(?:tran|rot|scal|sPiv|rPiv|ltm[0-3]|localTM|worldTM):")
_NUMBERISH = re.compile(r"[+-]?[0-9.][0-9.eE+-]*")
_REAL = re.compile(r"[+-]?(?:[0-9]++(?:\.[0-9]*+)?+|\.[0-9]++)(?:[eE][+-]?[0-9]++)?+|[+-]?(?i:nan|inf(?:inity)?)")
_INT = re.compile(r"[+-]?[0-9]+")
_DIALECT_WORDS = {Dialect.RTG18: "RTG 1.8", Dialect.RTG20: "RTG 2.0", Dialect.ANIMRTG: "AnimRTG"}


def looks_like_tag(word: str) -> bool:
    return bool(_TAG_WORD.fullmatch(word))


def expected_list(names: Iterable[str]) -> str:
    shown = sorted({_DISPLAY.get(n, n) for n in names if n not in _HIDDEN})
    if not shown:
        return "nothing more"
    if len(shown) == 1:
        return shown[0]
    return ", ".join(shown[:-1]) + " or " + shown[-1]


def is_int(word: str) -> bool:
    return bool(_INT.fullmatch(word))


def invalid_number(word: str) -> bool:
    """Looks like a number but is not one (``1.2.3``, ``12abc`` is not numeric-looking)."""
    return bool(_NUMBERISH.fullmatch(word)) and not _REAL.fullmatch(word)


def known_tag(word: str, dialect: Dialect) -> bool:
    return word in _TAGS[dialect] or word.startswith("OUTPUT_")


def foreign_dialect(word: str, dialect: Dialect) -> Dialect | None:
    """The other dialect whose tag ``word`` is, if it is not one of ``dialect``'s."""
    if word in _TAGS[dialect]:
        return None
    for other in (Dialect.RTG18, Dialect.RTG20):
        if other is not dialect and word in _TAGS[other]:
            return other
    return None


@lru_cache(maxsize=1024)  # a file repeats its unknown tags
def close_tags(word: str, dialect: Dialect) -> tuple[str, ...]:
    """The known tags close to ``word``, closest first (at most two: enough to say whether
    the nearest is the only one)."""
    candidates = sorted(_TAGS[dialect]) or sorted(_TAGS[Dialect.RTG20])
    import difflib  # only for a suggestion

    return tuple(difflib.get_close_matches(word, candidates, n=2, cutoff=0.6))


def unknown_tag_suggestion(word: str, dialect: Dialect) -> str:
    match = close_tags(word, dialect)
    return f"; did you mean {match[0]}?" if match else ""


def foreign_message(word: str, dialect: Dialect, other: Dialect) -> str:
    return f"{word} is {_DIALECT_WORDS[other]} syntax, not {_DIALECT_WORDS[dialect]}"


# --- the example table ----------------------------------------------------------------------
_PRE = "HEADER_TITLE t\nHEADER_VERSION v1.0\nNUMBER_OF_OBJECTS 1\nOUTPUT_VERT_NORMS off\n"
_PRE18 = "HEADER_TITLE t\nHEADER_VERSION v1.0\nHEADER_DATE d\nNUMBER_OF_OBJECTS 1\nOUTPUT_VERT_NORMS off\nTEXTURE_MODE color\n"

_COMMON_EXAMPLES: dict[str, list[str]] = {
    "an OBJECT_START line is `OBJECT_START <name> v<n> [n<n>] [t<n>] p<n>`": [
        "OBJECT_START\n",
        "OBJECT_START box q1\n",
        "OBJECT_START box v1 x\n",
    ],
    "a VERTEX line is `VERTEX local` or `VERTEX world`": ["OBJECT_START b v1 p1\nVERTEX space\n"],
    "the NORMAL, TEXCOORD, COLOR and POLYGON tags stand alone on their line": [
        "OBJECT_START b v1 p1\nPOLYGON x\n",
        "OBJECT_START b v1 p1\nNORMAL x\n",
        "OBJECT_START b v1 p1\nTEXCOORD x\n",
        "OBJECT_START b v1 p1\nCOLOR x\n",
    ],
    "a hierarchy list starts `HIERARCHY_LIST H|HX|HXP <top level count> top_level`": [
        "HIERARCHY_LIST Q\n",
        "HIERARCHY_LIST H 1 x\n",
        "HIERARCHY_LIST H x\n",
    ],
    "a hierarchy node line is `<level> G|P <name>`": [
        "HIERARCHY_LIST H 1 top_level\n0 Q a\n",
        "HIERARCHY_LIST H 1 top_level\n0\n",
        "HIERARCHY_LIST H 1 top_level\n0 P\n",
        "HIERARCHY_LIST H 1 top_level\n0 P a b\n",
    ],
    "a transform line is a tag and three numbers (`tran: x y z`)": [
        "HIERARCHY_LIST HX 1 top_level\n0 P a\ntran: 1 2\n",
        "HIERARCHY_LIST HX 1 top_level\n0 P a\ntran: 1 2 3 4\n",
        "HIERARCHY_LIST HX 1 top_level\n0 P a\ntran: x\n",
    ],
    "NUMBER_OF_OBJECTS takes one integer": ["NUMBER_OF_OBJECTS\n", "NUMBER_OF_OBJECTS x\n",
                                           "NUMBER_OF_OBJECTS 1 2\n"],
    "a flag line is `<FLAG> on|off`": ["OUTPUT_VERT_NORMS on off\n"],
}
_RTG20_EXAMPLES: dict[str, list[str]] = {
    "a material starts `MATERIAL <index>`": [
        "MATERIAL_LIST 1\nMATERIAL\n",
        "MATERIAL_LIST 1\nMATERIAL x\n",
    ],
    "AMBIENT, DIFFUSE, SPECULAR and EMMISION take three numbers": [
        "MATERIAL_LIST 1\nMATERIAL 0\nAMBIENT 1 2\n",
        "MATERIAL_LIST 1\nMATERIAL 0\nAMBIENT 1 2 3 4\n",
    ],
    "SHININESS and TRANSPARENCY take one number": [
        "MATERIAL_LIST 1\nMATERIAL 0\nSHININESS\n",
        "MATERIAL_LIST 1\nMATERIAL 0\nSHININESS 1 2\n",
    ],
    "a PowerAnimator texture line is `FILENAME <channel> file <path>`": [
        "MATERIAL_LIST 1\nMATERIAL 0\nFILENAME color x\n",
        "MATERIAL_LIST 1\nMATERIAL 0\nFILENAME\n",
    ],
    "USES_MATERIAL takes a material index and its name": [
        "OBJECT_START b v1 p1\nUSES_MATERIAL\n",
        "OBJECT_START b v1 p1\nUSES_MATERIAL x\n",
    ],
    "an ltm row is a tag and four numbers (`ltm3: tx ty tz 1`)": [
        "HIERARCHY_LIST HXP 1 top_level\n0 P a\nltm0: 1 2 3\n",
    ],
    "a FRAME line is `FRAME <number>`": ["ANIMATION_LIST\nFRAME\n", "ANIMATION_LIST\nFRAME x\n"],
    "an animation record is `OBJECT <name>` followed by its transform lines": [
        "ANIMATION_LIST\nFRAME 1\nOBJECT\n",
    ],
}
_RTG18_EXAMPLES: dict[str, list[str]] = {
    "a texture table starts `TEXTURE_TABLE <file.bin> <count> entries (header: <n> bytes)`": [
        "TEXTURE_TABLE\n",
        "TEXTURE_TABLE t.bin\n",
        "TEXTURE_TABLE t.bin 1\n",
        "TEXTURE_TABLE t.bin 1 entries\n",
        "TEXTURE_TABLE t.bin 1 entries (header:\n",
        "TEXTURE_TABLE t.bin 1 entries (header: 8\n",
        "TEXTURE_TABLE t.bin x entries (header: 8 bytes)\n",
    ],
    "a texture entry is `[index] RGBA <X_res> <Y_res> <source_shader> <byte_size>`": [
        "TEXTURE_TABLE t.bin 1 entries (header: 8 bytes)\n0 RGBA\n",
        "TEXTURE_TABLE t.bin 1 entries (header: 8 bytes)\n0 RGBA 8\n",
        "TEXTURE_TABLE t.bin 1 entries (header: 8 bytes)\n0 RGBA 8 8\n",
        "TEXTURE_TABLE t.bin 1 entries (header: 8 bytes)\n0 RGBA 8 8 s\n",
        "TEXTURE_TABLE t.bin 1 entries (header: 8 bytes)\nRGBA x 8 s 256\n",
    ],
    "TEXTURE_MODE is `color`, `per_shader` or `per_polygon`": [],
}
# AnimRTG streams are one bulk token: a bad stream line is diagnosed by diagnose_row.
_ANIMRTG_EXAMPLES: dict[str, list[str]] = {}


def examples(dialect: Dialect) -> dict[str, list[str]]:
    """The example table of ``dialect``: message → malformed inputs (tested)."""
    if dialect is Dialect.ANIMRTG:
        return _ANIMRTG_EXAMPLES
    prefix = _PRE18 if dialect is Dialect.RTG18 else _PRE
    table = {label: [prefix + text if not text.startswith(("NUMBER_OF", "OUTPUT_")) else
                     prefix.split("NUMBER_OF_OBJECTS")[0] + text for text in texts]
             for label, texts in _COMMON_EXAMPLES.items()}
    extra = _RTG18_EXAMPLES if dialect is Dialect.RTG18 else _RTG20_EXAMPLES
    for label, texts in extra.items():
        table[label] = [prefix + text for text in texts]
    return table


@cache
def _state_index(dialect: Dialect) -> dict[int, str]:
    from lark.exceptions import UnexpectedInput

    from rtglint.parse.grammars import parser
    from rtglint.parse.lark_hooks import state_number

    lark = parser(dialect)
    index: dict[int, str] = {}
    for label, texts in examples(dialect).items():
        for text in texts:
            try:
                lark.parse(text, start="start")
            except UnexpectedInput as error:
                state = state_number(error)
                if state is not None and state not in index:
                    index[state] = label
    return index


def example_message(dialect: Dialect, state: int | None) -> str | None:
    """The message of the known malformed lines that fail in parser state ``state``
    (:func:`rtglint.parse.lark_hooks.state_number` of the error), if any."""
    if state is None:
        return None
    return _state_index(dialect).get(state)


# --- bad rows ---------------------------------------------------------------------------------
_ROW_SHAPES = {
    "VERTEX": (3, "a VERTEX row is `x y z` (`i x y z` with index counters)"),
    "NORMAL": (3, "a NORMAL row is `x y z` (`i x y z` with index counters)"),
    "TEXCOORD": (2, "a TEXCOORD row is `u v` (`i u v` with index counters)"),
    "COLOR": (3, "a COLOR row is `r g b [a]` (`i r g b [a]` with index counters)"),
}


def diagnose_row(list_tag: str, tokens: list[str], dialect: Dialect) -> tuple[str, int, str]:
    """(code, token index, message) for a row of ``list_tag`` that does not fit its pattern."""
    if list_tag == "POLYGON":
        return _diagnose_polygon(tokens, dialect)
    if list_tag == "STREAM":
        return _diagnose_stream(tokens)
    width, shape = _ROW_SHAPES.get(list_tag, (3, "a row is three numbers"))
    for k, token in enumerate(tokens):
        if not _REAL.fullmatch(token):
            return _not_a_number(token, k, shape)
    max_width = width + (2 if list_tag == "COLOR" else 1)
    if len(tokens) < width:
        return "RTG101", len(tokens), f"{shape}; this row has {len(tokens)} value(s)"
    if len(tokens) > max_width:
        return "RTG101", max_width, f"{shape}; this row has {len(tokens)} values"
    if len(tokens) > width and not _INT.fullmatch(tokens[0]):
        return "RTG106", 0, f"the index counter {tokens[0]} is not an integer"
    return "RTG101", 0, shape


def _not_a_number(token: str, k: int, shape: str) -> tuple[str, int, str]:
    if invalid_number(token):
        return "RTG106", k, f"{token} is not a valid number"
    return "RTG101", k, f"{shape}; found {token!r} where a number belongs"


_POLY_SHAPE = "a polygon row is `[index] [num_verts] v i… [n i…] [t i…] [N x y z]`"
_POLY18_SHAPE = _POLY_SHAPE[:-1] + " [T k | RGB r g b]`"


def _diagnose_polygon(tokens: list[str], dialect: Dialect) -> tuple[str, int, str]:
    shape = _POLY18_SHAPE if dialect is Dialect.RTG18 else _POLY_SHAPE
    position = 0
    while position < len(tokens) and tokens[position] != "v":
        token = tokens[position]
        if not _INT.fullmatch(token):
            if _NUMBERISH.fullmatch(token):
                return "RTG106", position, f"{token} is not a valid integer"
            return "RTG101", position, f"{shape}; found {token!r} before the v group"
        position += 1
    if position == len(tokens):
        return "RTG101", 0, f"{shape}; this row has no v group"
    if position > 2:
        return "RTG101", 0, f"{shape}; {position} integers stand before v (at most an index and num_verts)"
    order = ["v", "n", "t", "N", "T", "C"]
    seen: list[str] = []
    while position < len(tokens):
        tag = tokens[position]
        key = "C" if tag == "RGB" else tag
        if key not in order:
            return _unexpected_in_polygon(tag, position, shape)
        if key in ("T", "C") and dialect is not Dialect.RTG18:
            return "RTG407", position, f"the polygon tail {tag} is RTG 1.8 syntax, not RTG 2.0"
        if key in seen or (seen and order.index(key) < order.index(seen[-1]) and key not in ("T", "C")):
            return "RTG101", position, f"{shape}; the {tag} group is out of place"
        seen.append(key)
        position += 1
        if key in ("v", "n", "t"):
            while position < len(tokens) and tokens[position] not in ("v", "n", "t", "N", "T", "C", "RGB"):
                if not _INT.fullmatch(tokens[position]):
                    return _bad_index(tokens[position], position, tag, shape)
                position += 1
        else:
            need = {"N": 3, "T": 1, "C": 3}[key]
            for k in range(need):
                if position + k >= len(tokens):
                    return "RTG101", position - 1, f"{tag} takes {need} number(s)"
                value = tokens[position + k]
                check = _INT if key == "T" else _REAL
                if not check.fullmatch(value):
                    return _bad_index(value, position + k, tag, shape) if key == "T" else _not_a_number(value, position + k, shape)
            position += need
    return "RTG101", 0, shape


def _unexpected_in_polygon(token: str, position: int, shape: str) -> tuple[str, int, str]:
    if _NUMBERISH.fullmatch(token):
        return "RTG106", position, f"{token} is not a valid integer"
    return "RTG101", position, f"{shape}; found {token!r}"


def _bad_index(token: str, position: int, tag: str, shape: str) -> tuple[str, int, str]:
    if _NUMBERISH.fullmatch(token):
        return "RTG106", position, f"the {tag} index {token} is not a valid integer"
    return "RTG101", position, f"{shape}; found {token!r} in the {tag} group"


_STREAM_SHAPE = "a stream line is `<frame>: <Channel> <value> [<Channel> <value> …]`"
_FRAME_STAMP = re.compile(r"[+-]?(?:[0-9]++(?:\.[0-9]*+)?+|\.[0-9]++):")
_CHANNEL = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def _diagnose_stream(tokens: list[str]) -> tuple[str, int, str]:
    if not _FRAME_STAMP.fullmatch(tokens[0]):
        if invalid_number(tokens[0].rstrip(":")):
            return "RTG106", 0, f"the frame {tokens[0]} is not a valid number"
        return "RTG101", 0, f"{_STREAM_SHAPE}; the line does not start with a frame"
    if len(tokens) == 1:
        return "RTG101", 1, f"{_STREAM_SHAPE}; the line has no channel"
    for k in range(1, len(tokens), 2):
        if not _CHANNEL.fullmatch(tokens[k]):
            return "RTG101", k, f"{_STREAM_SHAPE}; found {tokens[k]!r} where a channel name belongs"
        if k + 1 >= len(tokens):
            return "RTG101", k + 1, f"{_STREAM_SHAPE}; the channel {tokens[k]} has no value"
        value = tokens[k + 1]
        if not _REAL.fullmatch(value):
            return _not_a_number(value, k + 1, _STREAM_SHAPE)
    return "RTG101", 0, _STREAM_SHAPE
