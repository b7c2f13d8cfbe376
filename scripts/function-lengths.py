#!/usr/bin/env python3
"""Lists the functions under src/ longer than a limit, longest first.

A function is a definition (a free function, or a member defined in its class or outside it)
from its head to the closing brace at the head's indentation (the code is clang-formatted).
Lambdas and local classes count towards the function that holds them. Usage:
  scripts/function-lengths.py [--limit N] [--fail] [--exclude FILE]... [paths...]
                                                       (default: src/, limit 150)
With --fail, exits 1 when any function is longer than the limit (the ctest `function_lengths`).
--exclude leaves a file out (its path as listed, e.g. src/core/search_space_yaml.cpp): for
files whose split is under way elsewhere, so that the check still holds for every other file.
"""
import argparse
import pathlib
import re
import sys

CONTROL = re.compile(r"^\s*(if|for|while|switch|catch|do|else|try|return|namespace|struct|class|"
                     r"enum|union|extern)\b|\]\s*\(|\[[^\]]*\]\s*\{|=\s*\[")
HEAD = re.compile(r"^\s*[A-Za-z_~][\w:<>,\s\*&~\[\]]*\([^;{}]*\)[^;{}=]*\{$")


def functions(path):
    """Yields (lines, name, first line) of each function definition, members included."""
    lines = path.read_text().splitlines()
    i = 0
    while i < len(lines):
        if not lines[i].rstrip().endswith("{"):
            i += 1
            continue
        # The head may span lines: back to the line after the previous statement or blank.
        start = i
        while start > 0 and i - start < 8:
            prev = lines[start - 1].rstrip()
            if not prev or prev.endswith((";", "{", "}", ":")) or prev.lstrip().startswith(("//", "#")):
                break
            start -= 1
        head = " ".join(l.strip() for l in lines[start:i + 1])
        indent = len(lines[start]) - len(lines[start].lstrip())
        if HEAD.match(head) and not CONTROL.search(head):
            closing = " " * indent + "}"
            end = i + 1
            while end < len(lines) and not (lines[end].startswith(closing) and
                                            len(lines[end]) - len(lines[end].lstrip()) == indent):
                end += 1
            name = re.search(r"([\w:~]+)\s*\(", head)
            yield (end - start + 1, name.group(1) if name else head[:40], start + 1)
            i = end
        i += 1


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--limit", type=int, default=150)
    parser.add_argument("--fail", action="store_true")
    parser.add_argument("--exclude", action="append", default=[], metavar="FILE")
    parser.add_argument("paths", nargs="*", default=["src"])
    args = parser.parse_args()
    excluded = {pathlib.Path(e).as_posix() for e in args.exclude}
    found = []
    for root in args.paths:
        p = pathlib.Path(root)
        for f in sorted([p] if p.is_file() else p.rglob("*.cpp")):
            if f.as_posix() in excluded:
                continue
            for length, name, line in functions(f):
                if length > args.limit:
                    found.append((length, f"{f}:{line}", name))
    for length, where, name in sorted(found, reverse=True):
        print(f"{length:5d}  {where}  {name}")
    if args.fail and found:
        print(f"{len(found)} functions longer than {args.limit} lines: split them", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
