"""The scenario file format.

TOML with line numbers, typed specs, kinds, summaries, file lookup and the generated reference.
"""
