#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Fails when a function in a Core/ folder is longer than --max lines.

The VTK-free cores are meant to read as named phases with explicit inputs
and outputs (issue 26): a function of hundreds of lines whose numbered
comments are its outline, with lambdas that see the whole frame's state, is
what this check stops. The scan is a simple brace matcher, not a C++
parser: comments, string and character literals and preprocessor lines are
blanked, then a '{' at namespace or class scope whose declaration ends in
')' (with const / noexcept / override / a trailing return type / a
constructor's initialiser list) opens a function, counted from the first
line of its declaration to its closing brace; lambdas and local classes are
part of the function around them. Before scanning, the scanner is checked
on samples with known answers (a function of max + 1 lines must fail).

Usage: check_function_length.py [--max N] [--list] ROOT
"""
import argparse
import bisect
import os
import re
import sys

# Functions allowed over the limit for now, each with its length when it
# was allowed: the check fails when one grows past it, and when one is no
# longer over the limit (take it off). Empty since issue 26 split the last
# ones; an entry is a debt to name in the commit that adds it.
ALLOWED = {
}

KEYWORD_SCOPE = re.compile(r"\b(namespace|class|struct|union|enum)\b")
FUNCTION_END = re.compile(
    r"\)\s*(?:const\b|noexcept\b(?:\s*\([^()]*\))?|override\b|final\b|mutable\b|&&|&|\s)*"
    r"(?:->[^{};]*)?\s*$")
CTOR_INIT = re.compile(r"\)\s*(?:noexcept\b\s*)?:(?!:)")
NAME = re.compile(r"(~?[A-Za-z_][A-Za-z_0-9]*(?:::~?[A-Za-z_][A-Za-z_0-9]*)*|operator\s*\S+?)\s*\($")


def blank(source):
    """Source with comments, literals and preprocessor lines replaced by
    spaces (newlines kept, so line numbers stay)."""
    out = []
    i, n = 0, len(source)
    line_start = True
    while i < n:
        c = source[i]
        if line_start and c == "#":
            # a preprocessor line, with its continuations
            while i < n and source[i] != "\n":
                if source[i] == "\\" and i + 1 < n and source[i + 1] == "\n":
                    out.append(" \n")
                    i += 2
                    continue
                out.append(" ")
                i += 1
            continue
        if c == "/" and source.startswith("//", i):
            while i < n and source[i] != "\n":
                out.append(" ")
                i += 1
            continue
        if c == "/" and source.startswith("/*", i):
            end = source.find("*/", i + 2)
            end = n if end < 0 else end + 2
            out.append(re.sub(r"[^\n]", " ", source[i:end]))
            i = end
            continue
        if c == "R" and source.startswith('R"', i) and (i == 0 or not (source[i - 1].isalnum() or source[i - 1] == "_")):
            m = re.match(r'R"([^(\s]*)\(', source[i:])
            if m:
                end = source.find(")" + m.group(1) + '"', i)
                end = n if end < 0 else end + len(m.group(1)) + 2
                out.append(re.sub(r"[^\n]", " ", source[i:end]))
                i = end
                continue
        if c in "\"'":
            # a digit separator (1'000) is not a character literal
            if c == "'" and i > 0 and source[i - 1].isalnum() and i + 1 < n and source[i + 1].isalnum():
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and source[j] != c and source[j] != "\n":
                j += 2 if source[j] == "\\" else 1
            out.append(" " * (min(j, n - 1) - i + 1))
            i = j + 1
            continue
        out.append(c)
        line_start = c == "\n" or (line_start and c in " \t")
        i += 1
    return "".join(out)


def matching_open(text, close):
    """Index of the '(' that the ')' at close closes, or -1."""
    depth = 0
    for k in range(close, -1, -1):
        if text[k] == ")":
            depth += 1
        elif text[k] == "(":
            depth -= 1
            if depth == 0:
                return k
    return -1


def function_name(decl):
    """The name before a function declaration's parameter list ('lambda'
    where there is none)."""
    init = CTOR_INIT.search(decl)
    close = init.start() if init else decl.rfind(")")
    start = matching_open(decl, close)
    m = NAME.search(decl[:start + 1]) if start >= 0 else None
    return m.group(1) if m else "lambda"


def functions(source):
    """(name, first line, last line) of each function body at namespace or
    class scope, 1-based lines."""
    text = blank(source)
    newlines = [k for k, c in enumerate(text) if c == "\n"]

    def line_of(index):
        return bisect.bisect_left(newlines, index) + 1

    found = []
    stack = []  # 'scope', 'function', 'block' (inside a function), 'init' (a brace initialiser)
    statement_start = 0  # where the current declaration began
    opened = None  # (name, first line) of the open function
    for i, c in enumerate(text):
        if c not in "{};":
            continue
        if opened:
            if c == "{":
                stack.append("block")
            elif c == "}" and stack.pop() == "function":
                found.append((opened[0], opened[1], line_of(i)))
                opened = None
                statement_start = i + 1
            continue
        if stack and stack[-1] == "init":
            if c == "{":
                stack.append("init")
            elif c == "}":
                stack.pop()
            continue
        if c == ";":
            statement_start = i + 1
        elif c == "}":
            if stack:
                stack.pop()
            statement_start = i + 1
        else:
            decl = text[statement_start:i]
            if not decl.strip():
                stack.append("init")
            elif KEYWORD_SCOPE.search(decl) and "(" not in decl:
                stack.append("scope")
                statement_start = i + 1
            elif FUNCTION_END.search(decl) or (CTOR_INIT.search(decl) and not re.search(r"[\w>]\s*$", decl)):
                stack.append("function")
                first = statement_start + len(decl) - len(decl.lstrip())
                opened = (function_name(decl), line_of(first))
            else:
                stack.append("init")
    return found


def self_test(limit):
    body = "\n".join("  x += %d;" % k for k in range(limit - 2))
    sample = (
        "// a { in a comment\n"
        "namespace a {\n"
        "struct S {\n"
        "  S(int v) : V{v}, W(v) { const char* s = \"}{\"; }\n"
        "  int V, W;\n"
        "  int Get() const { return V; }\n"
        "};\n"
        "int Long(int x)\n{\n" + body + "\n}\n"  # limit + 1 lines with its signature
        "int Short(int x) {\n" + "\n".join(body.split("\n")[1:]) + "\n}\n"  # limit - 1 lines
        "const int table[] = { 1, 2, 3 };\n"
        "auto L = [](int x) {\n  return [x]() { return x; }();\n};\n"
        "}\n")
    got = {name: last - first + 1 for name, first, last in functions(sample)}
    expected = {"S": 1, "Get": 1, "Long": limit + 1, "Short": limit - 1, "lambda": 3}
    problems = [f"{name}: {got.get(name)} lines, expected {n}" for name, n in expected.items() if got.get(name) != n]
    if set(got) != set(expected):
        problems.append(f"functions found {sorted(got)}, expected {sorted(expected)}")
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--max", type=int, default=150)
    parser.add_argument("--list", action="store_true", help="print every function over --max / 2")
    parser.add_argument("root")
    args = parser.parse_args()
    problems = self_test(args.max)
    if problems:
        print("the scanner itself is wrong:\n  " + "\n  ".join(problems))
        return 2
    failures, seen = [], set()
    for folder, dirs, files in os.walk(args.root):
        dirs[:] = sorted(d for d in dirs if not d.startswith(".") and d != "build")
        if "Core" not in os.path.relpath(folder, args.root).split(os.sep):
            continue
        for f in sorted(files):
            if not f.endswith((".cpp", ".h", ".cxx", ".hpp")):
                continue
            path = os.path.join(folder, f)
            rel = os.path.relpath(path, args.root)
            with open(path, encoding="utf-8", errors="replace") as handle:
                source = handle.read()
            for name, first, last in functions(source):
                n = last - first + 1
                key = f"{rel}:{name}"
                if args.list and n > args.max // 2:
                    print(f"{n:5d}  {key} (line {first})")
                if key in ALLOWED:
                    seen.add(key)
                    if n > ALLOWED[key]:
                        failures.append(f"{key} (line {first}): {n} lines, allowed {ALLOWED[key]} for now")
                    elif n <= args.max:
                        failures.append(f"{key} (line {first}): {n} lines now, take it off the allow-list")
                elif n > args.max:
                    failures.append(f"{key} (line {first}): {n} lines, more than {args.max}")
    for key in sorted(set(ALLOWED) - seen):
        failures.append(f"{key}: on the allow-list but no longer found (take it off)")
    if failures:
        print(f"{len(failures)} function(s) in Core/ folders too long:\n  " + "\n  ".join(failures))
        return 1
    print(f"no function in a Core/ folder over {args.max} lines (allowed for now: {len(ALLOWED)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
