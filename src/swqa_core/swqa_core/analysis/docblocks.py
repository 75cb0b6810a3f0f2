"""Generated blocks of the docs: ``<!-- BEGIN name -->`` ... ``<!-- END name -->``.

The prose of a document is written by hand; the tables and numbers between the markers
come from a command, which rewrites them (``update_blocks``), and a test checks that they
are current (``stale_blocks``).
"""

import re
from pathlib import Path

__all__ = ["update_blocks", "stale_blocks", "markdown_table", "print_blocks"]


def _pattern(name):
    return re.compile(rf"(<!-- BEGIN {re.escape(name)} -->\n)(.*?)(<!-- END {re.escape(name)} -->)",
                      re.S)


def update_blocks(path, blocks):
    """Rewrite each block ``name -> lines`` of the markdown file ``path``; KeyError for a
    block the file does not have."""
    text = Path(path).read_text()
    for name, lines in blocks.items():
        pattern = _pattern(name)
        if not pattern.search(text):
            raise KeyError(f"{path} has no block {name}")
        body = "\n".join(lines) + "\n"
        text = pattern.sub(lambda m: m.group(1) + body + m.group(3), text)
    Path(path).write_text(text)


def print_blocks(blocks):
    """Print each block ``name -> lines`` under a ``## name`` heading (a report's output)."""
    for name, lines in blocks.items():
        print(f"\n## {name}")
        print("\n".join(lines))


def stale_blocks(path, blocks):
    """Names of the blocks of ``path`` that differ from ``blocks`` (or are missing)."""
    text = Path(path).read_text()
    stale = []
    for name, lines in blocks.items():
        found = _pattern(name).search(text)
        if not found or found.group(2) != "\n".join(lines) + "\n":
            stale.append(name)
    return stale


def markdown_table(headers, rows):
    """A markdown table with aligned columns (a list of lines)."""
    widths = [max(len(str(h)), *(len(str(r[i])) for r in rows)) for i, h in enumerate(headers)]
    line = "| " + " | ".join(str(h).ljust(w) for h, w in zip(headers, widths)) + " |"
    sep = "|" + "|".join("-" * (w + 2) for w in widths) + "|"
    body = ["| " + " | ".join(str(c).ljust(w) for c, w in zip(r, widths)) + " |" for r in rows]
    return [line, sep, *body]
