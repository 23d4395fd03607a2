"""The tuning thresholds: every size at which rtglint reads, decodes, checks or runs another
way, each with the measurement behind it. Nothing here changes a report, only how fast it
comes and how much memory it takes (limits that change a report, such as the largest file
read or the header's read limit, sit with what they limit).

The modules read them at the time of use (``tuning.NAME``), so a test lowers one with
``monkeypatch.setattr(tuning, "NAME", ...)`` and small inputs take the big-file paths; the
engine's and the model's modules import theirs by name. Instruction counts are callgrind's
(``rtglint check --no-cache --format json`` of files from ``bench/generate.py``, one process
unless a child is the point, modules compiled); with a child, the count is that of the
lint's own process (the work on its critical path). Times are medians of alternating runs;
"MiB" and "KiB" are powers of two, "MB" powers of ten.
"""

from __future__ import annotations

# --- reading a file (rtglint.reading) -----------------------------------------------------------
# Files from 16 MiB on are memory-mapped, smaller ones read into bytes: a 14 MB Maya file
# lints in the same time either way (266 against 267 ms, 9 alternating cold runs), and a
# file cut short while it is read cannot raise SIGBUS below 16 MiB.
MAP_AT = 1 << 24
# Files from 3 MiB on are decoded elided (rtglint.reading.elided) where they allow it: the
# parser reads a few kilobytes instead of the whole text, and no str of the whole file is
# made. What it saves grows with the file (Maya files, instructions whole -> elided):
# 1 MiB 950 -> 964 M (+1.4%), 2.1 MB 1,099 -> 1,077 M (-2.0%), 3.1 MB 1,223 -> 1,173 M
# (-4.1%), 4.2 MB 1,459 -> 1,337 M (-8.3%), 14.4 MB 2,731 -> 2,335 M (-14.5%; peak RSS 94 ->
# 84 MB). (Memory-mapped files, from MAP_AT on, are always elided.)
ELIDE_FILES_FROM = 3 << 20
# A list's rows from 16 KiB on are left out of an elided text, and decoded from the file's
# bytes (no str of them, no scan of them by the parser). Not below GATHER_BELOW: a list left
# out is never gathered. Maya files of 100 objects, 28 MiB: lists from 256 KiB left out
# 5,316 M instructions, from 128 KiB 4,824 M, 64 KiB 4,685 M, 32 KiB 4,536 M, 16 KiB 4,404 M
# (-17%); 16 MB: 3,584 -> 3,165 M (-12%); files of small lists alone (600 objects in 13 MB,
# 5,000 in 5.8 MB) and of big ones (an rtg18 object of 9.3 MB) unchanged (+0.04%, +0.01%,
# +0.1%).
ELIDE_LISTS_FROM = 1 << 14
# The reading pass of an elided file looks at 1 MiB at a time, so that a file of millions of
# tag lines never holds them all; its temporaries stay a few MiB.
PASS_CHUNK = 1 << 20
# Files from 32 MiB on are read by two processes, half each: on a 78.6 MB Maya file the
# lint's own process runs 5,526 M instructions reading it alone, 5,025 M with the child.
SPLIT_PASS_AT = 1 << 25
# The reading pass keeps the start of every 64th line of an elided file, from which any line
# is found again by scanning at most 63 lines: 8 bytes per 64 lines (128 KiB for a file of a
# million lines).
CHECKPOINT = 64
# From 64 KiB on, the CRs, CRLFs and LFs of a file decoded whole are counted with numpy:
# the three bytes.count passes cost 10.6M instructions on the 736 KB CRLF Maya export of the
# corpus (horse_maya.rtg), numpy 4.5M: 5% of that file's lint in a batch.
COUNT_WITH_NUMPY_AT = 1 << 16
# The command line lets the heap keep what a file's temporaries freed
# (rtglint.reading.file_bytes.keep_freed_heap): blocks below 4 MiB come from the heap, which
# gives its free top back beyond 8 MiB. Over 120 corpus exports (20 copies of each) in one
# run: 25,910 -> 8,445 page faults, 0.10 -> 0.05 s of system time (medians of 11, alternated).
HEAP_MAP_FROM = 4 << 20
HEAP_TRIM_FROM = 8 << 20
# From 32 KiB on, the tag lines of a text are found once by numpy, and the end of each list's
# rows looked up in them (rtglint.parse.grammars.RowEnds), instead of a search from each list
# that tries a match at every line end (callgrind, one more lint_bytes, millions): player.rtg
# 70.2 -> 62.6, horse_maya.rtg 112.4 -> 96.7, head.rtg 37.9 -> 35.9, torso.rtg 29.2 -> 27.8;
# about even at 20 KB (maya_80 9.67 -> 9.71), and it would cost 0.4 M on a 2.3 KB file and
# 1% on 100 small objects in 60 KB (83.7 -> 84.6), where the search is short.
INDEX_TAG_LINES_FROM = 1 << 15
# A line among the first 256 of a text is found by scanning from the top, without the line
# index (a numpy array of every line start): a finding on an input the parser never sees
# (RTG004, no dialect) is reported without importing numpy, 613 -> 407 M instructions. (A
# parsed file with findings near the top pays a scan per finding instead: broken_maya.rtg
# 918 -> 924 M, +0.6%.)
NEAR_LINES = 256

# --- decoding rows (rtglint.parse.rows; routes.py says where each is used) -----------------------
# Lists below 16 KiB are gathered with the document's others of their kind and decoded
# together: decoded alone, such a list costs about as much in set-up as in its rows
# (10^4 objects of 10 polygons: 1.95 -> 1.41 s; 100 objects of 120: 89 -> 54 ms; lists of
# 25 KB and more, gathered, were no faster).
GATHER_BELOW = 1 << 14
# The gathered lists of one kind are joined in blocks of at most 1 MiB, as big lists are
# decoded in chunks of that size: the temporaries of a joined block stay bounded (10^4
# objects of 100 polygons, 26 MB: peak RSS 255 -> 191 MB, in the same time).
JOINED = 1 << 20
# A piece of rows below 1 KiB is decoded row by row, which is faster there than numpy's
# set-up (so its values stay float64, as the row-by-row path keeps them).
SMALL = 1 << 10
# Lists are decoded 1 MiB at a time, the unit of work two processes share out too: the
# temporaries stay bounded (a 30.6 MiB Maya file, one process: 256 KiB chunks 4,116 M
# instructions and a peak RSS of 84 MB, 1 MiB 4,057 M and 86 MB, 4 MiB 3,991 M and 118 MB).
CHUNK = 1 << 20
# Lists from 16 MiB on are decoded by two processes, chunk by chunk. A 28 MB file of one
# 27 MB POLYGON list: one process 5,877 M instructions, the lint's process 4,026 M with the
# child (-31%). Where the lists are of comparable size (the 78.6 MB Maya file), sharing them
# list by list (SHARE_AT) already keeps the child busy: 5,057 M, chunks 5,025 M (-0.6%).
SPLIT_AT = 1 << 24
# The lists neither gathered nor split are shared with a second process list by list where
# they add up to 4 MiB or more (a 14 MB Maya file 0.42 -> 0.36 s; a 5 MB one unchanged; a
# 28 MiB Maya file of 100 objects: the lint's process 5,314 -> 4,207 M instructions, -21%).
SHARE_AT = 1 << 22
# Shared memory reserved for a child's arrays, per byte of rows: a row's arrays take up to
# about five times its text (``0 0 0`` as three float64 and a line number); what does not
# fit goes through the pipe (the 1M-polygon Maya file ~0.1 s faster, peak RSS 265 -> 292 MB).
ARENA_PER_BYTE = 6
# Rows of an index counter and values (SHOW_INDEX_COUNTERS on) are checked by a walk along
# each row's first token, up to 12 bytes of indentation and counter (a longer one is left to
# the token scan): 19.4 -> 12.8 ms per MiB of counted VERTEX rows.
COUNTER_SCAN = 12
# AnimRTG stream lines are converted to columns 4096 lines at a time: a bounded list of
# tokens, never a Python object per number for the whole stream.
STREAM_LINES_AT_ONCE = 1 << 12

# --- checking rows (rtglint.model.joined) ---------------------------------------------------------
# An object with at least 256 rows of a kind is a joined table of its own (no copy): the
# joined copies are only of small objects (the 1M-polygon Maya file in 100 objects back to a
# peak RSS of 143 MB).
ALONE_ROWS = 256
# Small objects' rows are joined up to 65536 rows a table: the size bounds the joined
# copies, and barely the time (5,000 small objects: 4096 rows 6,498 M instructions, 65536
# 6,497 M, 2^20 6,507 M).
JOINED_ROWS = 1 << 16

# --- running many files (rtglint.engine) ----------------------------------------------------------
# What linting a file costs, in bytes of a typical file: its size plus FILE_WEIGHT (reading,
# sniffing, setting up the parse and the rules: about 2 ms, what 32 KiB take). The workers
# are started only when they would save at least POOL_MIN_SAVING of that (about 0.4 s):
# starting them (the forkserver, its imports) costs about 0.3 s.
FILE_WEIGHT = 32 << 10
POOL_MIN_SAVING = 8 << 20
# The worker pool's batches: each about 1/(workers x 4) of the work still to send (largest
# files first, so the last batches are small and the workers finish together), at least
# 1 MiB of weighed work, at most 64 files.
BATCH_SHARE = 4
MIN_BATCH_WORK = 1 << 20
MAX_BATCH_FILES = 64
