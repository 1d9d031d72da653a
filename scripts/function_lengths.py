#!/usr/bin/env python3
"""Functions longer than a limit in the C++ sources (src/, include/): a brace-matching scan, not a
parser. A body counts from the line of its opening brace to the line of its closing one; namespace,
class, struct, enum and extern "C" braces are containers, not bodies; lambdas and blocks count
towards the function that holds them.
usage: scripts/function_lengths.py [LIMIT]   (default 60; prints "lines file:line head", longest first)"""
import glob
import os
import re
import sys

limit = int(sys.argv[1]) if len(sys.argv) > 1 else 60
root = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
files = sorted({f for pattern in ("src/**/*.cpp", "src/**/*.hpp", "src/**/*.inc", "include/**/*.hpp")
                for f in glob.glob(os.path.join(root, pattern), recursive=True)})
container = re.compile(r'\bnamespace\b[\w:\s]*$|\b(struct|class|union|enum)\b[^;(){}]*$|extern\s*"C"\s*$')
found = []
for path in files:
    lines = open(path).read().split("\n")
    stack, pending = [], ""
    for number, line in enumerate(lines):
        text = re.sub(r'"([^"\\]|\\.)*"', '""', re.sub(r"//.*", "", line))
        head = pending
        for ch in text:
            head += ch
            if ch == "{":
                before = head[:-1]
                if container.search(before):
                    stack.append("container")
                elif all(s == "container" for s in stack) and re.search(r"\)[^;{}]*$", before):
                    stack.append(number)  # a function body opens here
                else:
                    stack.append("block")
                head = ""
            elif ch == "}":
                if stack:
                    opened = stack.pop()
                    if isinstance(opened, int) and number - opened + 1 > limit:
                        found.append((number - opened + 1, os.path.relpath(path, root), opened + 1, lines[opened].strip()[:70]))
                head = ""
            elif ch == ";":
                head = ""
        pending = head[-300:]
for n, path, line, text in sorted(found, reverse=True):
    print(f"{n:4d} {path}:{line} {text}")
print(f"{len(found)} functions over {limit} lines", file=sys.stderr)
