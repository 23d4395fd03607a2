"""The row decoders: a VERTEX, NORMAL, TEXCOORD, COLOR or POLYGON list's rows turned into
the arrays of :mod:`rtglint.model.rows`, every row checked against the grammar's row
pattern. :mod:`~rtglint.parse.rows.routes` declares which decoders each list kind goes
through, by its size: gathered with the document's other small lists, in two processes,
or alone, a chunk at a time, each chunk by the kind's bulk decoders (``vectors``,
``polygons``) or else row by row. Part of ``parse``; it may import what ``parse`` imports
and ``parse.messages``, but not the rest of ``parse`` (the builder calls the decoders, not
the other way)."""
