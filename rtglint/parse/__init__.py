"""Text to document: the dialect's Lark grammar and parser, every hook into Lark's
internals (``lark_hooks``, the one module that touches them), error recovery and its
messages, sections read whole (objects, the preamble, materials, the hierarchy), and the
builder that makes the :class:`~rtglint.model.document.Document`. The row decoders are
``parse.rows``. It may import ``model``, ``reading`` and ``support``."""
