"""Reading descriptions from stdin for the ``--jsonl`` modes."""

from __future__ import annotations

import sys
from collections.abc import Iterator


def stdin_lines(command: str) -> Iterator[str]:
    """stdin's lines, each decoded as UTF-8 on its own.

    An undecodable byte becomes U+FFFD, with a warning naming the line: strict decoding of a
    whole block would raise and lose every line of the batch. Universal newlines, as text-mode
    reading splits: a line ends at LF, CRLF or a lone CR, and comes with ``"\\n"``.
    """
    if not hasattr(sys.stdin, "buffer"):  # already text (e.g. io.StringIO)
        yield from sys.stdin
        return
    pieces = (piece for chunk in sys.stdin.buffer for piece in chunk.splitlines())
    for lineno, raw in enumerate(pieces, 1):
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError:
            text = raw.decode("utf-8", errors="replace")
            print(f"graspkit {command}: line {lineno}: warning: undecodable bytes replaced by U+FFFD",
                  file=sys.stderr)
        yield text + "\n"
