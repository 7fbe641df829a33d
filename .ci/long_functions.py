#!/usr/bin/env python3
"""Fails when a function is longer than the limit (default 80 lines, signature to closing brace,
or to a Python function's last line) in the Rust of crates/, python/rust and benches/, and in
the Python of python/ and benches/.

Rust is not parsed: comments and string literals are blanked, then braces are counted. A
signature ends without a body (a trait method) at the first `;` outside parentheses, brackets
and angle brackets before the first `{`, so `fn f() -> [T; 8] {` has a body. Python functions
are measured with `ast` (decorators excluded)."""

import ast
import re
import sys
from pathlib import Path

LIMIT = int(sys.argv[1]) if len(sys.argv) > 1 and sys.argv[1].isdigit() else 80
ROOT = Path(__file__).resolve().parent.parent
RUST_DIRS = ("crates", "python/rust", "benches")
PYTHON_DIRS = ("python", "benches")
FN = re.compile(r"^\s*(pub(\([^)]*\))?\s+)?(const\s+)?(async\s+)?(unsafe\s+)?fn\s+(\w+)")


def code(line: str) -> str:
    """The line without its `//` comment and without string and char literals."""
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(\\.|[^'\\])'", "''", line)
    return line.split("//", 1)[0]


class Signature:
    """Reads a signature character by character until its body opens or a `;` ends it."""

    def __init__(self):
        self.nesting = 0

    def ends(self, text: str):
        """`"body"` when a `{` opens the body on this line, `"bodiless"` when a top-level `;`
        ends the declaration, None when the signature goes on."""
        previous = ""
        for ch in text:
            if ch in "([":
                self.nesting += 1
            elif ch in ")]":
                self.nesting -= 1
            elif ch == "<":
                self.nesting += 1
            elif ch == ">" and previous != "-" and previous != "=":
                self.nesting -= 1
            elif ch == "{":
                return "body"
            elif ch == ";" and self.nesting <= 0:
                return "bodiless"
            previous = ch
        return None


def rust_functions(path: Path):
    lines = path.read_text().splitlines()
    i = 0
    while i < len(lines):
        m = FN.match(lines[i])
        if not m:
            i += 1
            continue
        start, depth, opened = i, 0, False
        signature = Signature()
        j = i
        while j < len(lines):
            text = code(lines[j])
            if not opened:
                end = signature.ends(text)
                if end == "bodiless":
                    break
                opened = end == "body"
                if opened:
                    text = text[text.index("{"):]
                else:
                    j += 1
                    continue
            depth += text.count("{") - text.count("}")
            if depth <= 0:
                yield m.group(6), start + 1, j - start + 1
                break
            j += 1
        i = start + 1


def python_functions(path: Path):
    tree = ast.parse(path.read_text(), filename=str(path))
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            yield node.name, node.lineno, node.end_lineno - node.lineno + 1


def sources():
    for folder in RUST_DIRS:
        for path in sorted((ROOT / folder).rglob("*.rs")):
            yield path, rust_functions
    for folder in PYTHON_DIRS:
        for path in sorted((ROOT / folder).rglob("*.py")):
            yield path, python_functions


def self_test() -> int:
    """The gate on sources it must judge: a long function whose signature has a `;` inside
    brackets (the hole that let `beam_spans` through), a bodiless trait method before a short
    function, and a long Python function."""
    import tempfile

    body = "".join(f"    let x{i} = {i};\n" for i in range(85))
    rust = (
        "trait T {\n    fn declared(&self) -> [u8; 8];\n}\n"
        "fn short() -> u8 {\n    1\n}\n"
        f"fn spans(\n    corners: &[f64; 8],\n) -> Option<[Option<u8>; 3]> {{\n{body}    None\n}}\n"
    )
    python = "def long():\n" + "".join(f"    x{i} = {i}\n" for i in range(85))
    with tempfile.TemporaryDirectory() as folder:
        (Path(folder) / "a.rs").write_text(rust)
        (Path(folder) / "a.py").write_text(python)
        found_rust = [(n, size) for n, _, size in rust_functions(Path(folder) / "a.rs")]
        found_python = [(n, size) for n, _, size in python_functions(Path(folder) / "a.py")]
    expected_rust = [("short", 3), ("spans", 90)]
    if found_rust != expected_rust or found_python != [("long", 86)]:
        print(f"self-test failed: {found_rust} {found_python}", file=sys.stderr)
        return 1
    print("the gate's self-test passes")
    return 0


def main() -> int:
    if "--self-test" in sys.argv:
        return self_test()
    long = [
        (n, path.relative_to(ROOT), line, name)
        for path, functions in sources()
        if "target" not in path.relative_to(ROOT).parts
        and not any(part.startswith(".") or part == "__pycache__" for part in path.parts)
        for name, line, n in functions(path)
        if n > LIMIT
    ]
    for n, path, line, name in sorted(long, reverse=True):
        print(f"{path}:{line}: fn {name} is {n} lines (limit {LIMIT})")
    if long:
        print(f"{len(long)} functions over {LIMIT} lines", file=sys.stderr)
        return 1
    print(f"no function over {LIMIT} lines in {', '.join(sorted(set(RUST_DIRS + PYTHON_DIRS)))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
