"""The document model: one RTG or AnimRTG file as frozen records with spans, bulk rows
as numpy arrays, the hierarchy's matrices, the row tables of many objects joined for the
per-row checks, and the typed cache of what the checks derive once (``Document.derived``).
No Lark type reaches it. It may import ``reading`` and ``support``."""
