"""Text from layout files, stored records and plugins is data, not terminal control: names
that hold control characters are refused where they are read, and any other such text is
escaped before it is printed."""

from __future__ import annotations

import re

#: C0 controls, DEL and the C1 controls (U+0080-U+009F): what a terminal may act on
CONTROL = re.compile("[\x00-\x1f\x7f-\x9f]")


def has_control(text: str) -> bool:
    return CONTROL.search(text) is not None


def printable(text: object) -> str:
    """``str(text)`` with every control character escaped (``\\x1b``, ``\\u009b``), so that it
    prints as the characters it holds and nothing else."""
    return CONTROL.sub(_escape, str(text))


def _escape(match: "re.Match[str]") -> str:
    code = ord(match.group())
    return f"\\x{code:02x}" if code < 0x80 else f"\\u{code:04x}"
