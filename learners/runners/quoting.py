r"""Text from a policy file, quoted for the file or terminal it goes into: names are data, never code.

A policy file is what people share, and its names (axis names, units, the action's name, the
``meta`` keys and values) are free text. Nothing from it reaches a generated file or a terminal
except through one of these functions:

- :func:`visible`: every character that is not printable (C0 and C1 controls such as ESC, DEL,
  line and paragraph separators, bidi and other format characters, surrogates) becomes a
  visible escape (``\x1b``, ``\u202e``); a backslash is doubled, so the escape is unambiguous.
- :func:`markdown`: :func:`visible`, then every ASCII punctuation character backslash-escaped
  (CommonMark: an escaped punctuation character is always literal text, so no emphasis, link,
  autolink, HTML tag, entity, table cell or code fence can start from a name).
- :func:`sh`: :func:`visible`, then single-quoted for the POSIX shell (one line: no newline can
  end a comment or start a command).
- :func:`c_string`, :func:`cs_string`, :func:`gd_string`, :func:`js_string`: a double-quoted
  string literal of C99, C#, GDScript (Godot 3) and JavaScript holding exactly the text, written in
  printable ASCII only (every other character, the quote, the backslash, the backtick, ``?``
  (C trigraphs), ``<`` (``</script>``) and ``$`` escaped; GDScript keeps a printable character
  above U+FFFF as itself, see :func:`gd_string`).
"""

from __future__ import annotations

import string

_PUNCTUATION = frozenset(string.punctuation)


def _safe(ch: str) -> bool:
    return ch == " " or (ch.isprintable() and ch != "\\")


def _escape(ch: str) -> str:
    n = ord(ch)
    if ch == "\\":
        return "\\\\"
    return f"\\x{n:02x}" if n < 0x100 else f"\\u{n:04x}" if n < 0x10000 else f"\\U{n:08x}"


def visible(text: str) -> str:
    """``text`` with every non-printable character (and the backslash) as a visible escape."""
    return "".join(ch if _safe(ch) else _escape(ch) for ch in text)


def markdown(text: str) -> str:
    """``text`` as literal Markdown inline text: :func:`visible`, then ASCII punctuation escaped."""
    return "".join("\\" + ch if ch in _PUNCTUATION else ch for ch in visible(text))


def sh(text: str) -> str:
    """``text`` (through :func:`visible`) as one single-quoted POSIX shell word."""
    return "'" + visible(text).replace("'", "'\\''") + "'"


def _literal(text: str, escape) -> str:  # noqa: ANN001
    out = []
    for ch in text:
        n = ord(ch)
        plain = 0x20 <= n < 0x7F and ch not in '"\\`?<$\''
        out.append(ch if plain else escape(n))
    return '"' + "".join(out) + '"'


def _utf16(n: int) -> list[int]:
    if n < 0x10000:
        return [n]
    n -= 0x10000
    return [0xD800 + (n >> 10), 0xDC00 + (n & 0x3FF)]


def c_string(text: str) -> str:
    """A C99 string literal of the UTF-8 bytes of ``text`` (octal escapes: never greedy past three)."""
    data = text.encode("utf-8", "surrogatepass")
    out = []
    for b in data:
        ch = chr(b)
        out.append(ch if 0x20 <= b < 0x7F and ch not in '"\\`?<$\'' else f"\\{b:03o}")
    return '"' + "".join(out) + '"'


def cs_string(text: str) -> str:
    r"""A C# regular string literal (``\uXXXX`` escapes, UTF-16 surrogate pairs above U+FFFF)."""
    return _literal(text, lambda n: "".join(f"\\u{u:04x}" for u in _utf16(n)))


def js_string(text: str) -> str:
    r"""A JavaScript string literal (``\uXXXX`` escapes, UTF-16 surrogate pairs above U+FFFF)."""
    return _literal(text, lambda n: "".join(f"\\u{u:04x}" for u in _utf16(n)))


def gd_string(text: str) -> str:
    r"""A GDScript (Godot 3) string literal with ``\uXXXX`` escapes.

    Above U+FFFF: the character itself if it is printable (Godot 3 strings hold it, its ``\u``
    escape does not reach it), else U+FFFD.
    """
    def escape(n: int) -> str:
        if n < 0x10000:
            return f"\\u{n:04x}"
        return chr(n) if chr(n).isprintable() else "\\ufffd"
    return _literal(text, escape)
