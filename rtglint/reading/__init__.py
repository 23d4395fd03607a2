"""Reading an input: a file's bytes (read or memory-mapped), bytes to text (encodings,
line ends, the elided text of a big file), positions in it (:class:`~rtglint.reading.source.Span`), the dialect and profile a
text is written in, what a reader finds (findings and issues) and the companion files beside
an asset (the ``.bin``, textures), read safely. It may import ``support``."""
