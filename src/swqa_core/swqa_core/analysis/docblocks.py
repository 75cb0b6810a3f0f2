"""Generated blocks of the docs: ``<!-- BEGIN name -->`` ... ``<!-- END name -->``.

The prose of a document is written by hand; the tables and numbers between the markers
come from a command, which rewrites them (``update_blocks``), and a test checks that they
are current (``stale_blocks``).

Current means: the same text, and the same numbers as printed, where a decimal number
may differ by one unit in its last printed digit. The generated numbers are rounded
results of floating-point computations, and another CPU or libm changes those in the
last bits (docs/design.md, "What is exact where"); a value that lies on a rounding
boundary then prints one digit off (and a value of about 0 may print as -0.000). Integers
(counts, sizes) must match exactly, and so must every word and unit; runs of spaces
count as one (a table's padding follows the width of its numbers).
"""

import re
from decimal import Decimal
from pathlib import Path

__all__ = ["update_blocks", "stale_blocks", "same_printout", "markdown_table", "print_blocks"]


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


# A decimal number as printed: digits with a point, and an optional exponent.
_DECIMAL = re.compile(r"[-+]?\d+\.\d+(?:[eE][-+]?\d+)?")
_SPACES = re.compile(r" +")


def _last_digit_unit(text):
    """One unit in the last printed digit of the decimal ``text`` (1.2340 -> 0.0001)."""
    mantissa, _, exponent = text.lower().partition("e")
    decimals = len(mantissa.partition(".")[2])
    return Decimal(1).scaleb(-decimals + (int(exponent) if exponent else 0))


def same_printout(documented, generated):
    """True when two texts are equal but for decimal numbers that differ by at most one
    unit in the documented number's last printed digit (module docstring)."""
    if documented == generated:
        return True
    doc_parts, gen_parts = (
        [_SPACES.sub(" ", part) for part in _DECIMAL.split(text)]
        for text in (documented, generated))
    if doc_parts != gen_parts:
        return False            # words, integers, signs or the count of numbers differ
    for doc, gen in zip(_DECIMAL.findall(documented), _DECIMAL.findall(generated)):
        if abs(Decimal(doc) - Decimal(gen)) > _last_digit_unit(doc):
            return False
    return True


def stale_blocks(path, blocks):
    """Names of the blocks of ``path`` that differ from ``blocks`` (or are missing), as
    ``same_printout`` compares them."""
    text = Path(path).read_text()
    stale = []
    for name, lines in blocks.items():
        found = _pattern(name).search(text)
        if not found or not same_printout(found.group(2), "\n".join(lines) + "\n"):
            stale.append(name)
    return stale


def markdown_table(headers, rows):
    """A markdown table with aligned columns (a list of lines)."""
    widths = [max(len(str(h)), *(len(str(r[i])) for r in rows)) for i, h in enumerate(headers)]
    line = "| " + " | ".join(str(h).ljust(w) for h, w in zip(headers, widths)) + " |"
    sep = "|" + "|".join("-" * (w + 2) for w in widths) + "|"
    body = ["| " + " | ".join(str(c).ljust(w) for c, w in zip(r, widths)) + " |" for r in rows]
    return [line, sep, *body]
