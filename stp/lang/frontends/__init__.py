"""The front ends: one per dialect (``native`` for ``stp``, ``tu``, ``cmd``, ``cmd02``),
their grammars (``grammars/*.lark``, package data), the shared parsing machinery
(``_syntax``, ``_fastlalr``) and the dialect table (``dialects``). A front end turns
text into an :mod:`stp.lang.ir` module; it never resolves names.
"""
