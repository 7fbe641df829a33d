#!/usr/bin/env python3
"""Fails when a function in crates/ is longer than the limit (default 80 lines, signature to
closing brace). Comments and strings are not parsed: a brace inside a string or a comment
would miscount, which the crates do not do at the start of a line's code."""

import re
import sys
from pathlib import Path

LIMIT = int(sys.argv[1]) if len(sys.argv) > 1 else 80
FN = re.compile(r"^\s*(pub(\([^)]*\))?\s+)?(const\s+)?(async\s+)?(unsafe\s+)?fn\s+(\w+)")


def code(line: str) -> str:
    """The line without its `//` comment and without string and char literals."""
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(\\.|[^'\\])'", "''", line)
    return line.split("//", 1)[0]


def functions(path: Path):
    lines = path.read_text().splitlines()
    i = 0
    while i < len(lines):
        m = FN.match(lines[i])
        if not m:
            i += 1
            continue
        start, depth, opened = i, 0, False
        j = i
        while j < len(lines):
            text = code(lines[j])
            if not opened and ";" in text and "{" not in text:
                break  # a declaration without a body (a trait method)
            depth += text.count("{") - text.count("}")
            opened = opened or "{" in text
            if opened and depth <= 0:
                yield m.group(6), start + 1, j - start + 1
                break
            j += 1
        i = start + 1


def main() -> int:
    root = Path(__file__).resolve().parent.parent / "crates"
    long = [
        (n, path.relative_to(root.parent), line, name)
        for path in sorted(root.rglob("*.rs"))
        if "/target/" not in str(path)
        for name, line, n in functions(path)
        if n > LIMIT
    ]
    for n, path, line, name in sorted(long, reverse=True):
        print(f"{path}:{line}: fn {name} is {n} lines (limit {LIMIT})")
    if long:
        print(f"{len(long)} functions over {LIMIT} lines", file=sys.stderr)
        return 1
    print(f"no function in crates/ over {LIMIT} lines")
    return 0


if __name__ == "__main__":
    sys.exit(main())
