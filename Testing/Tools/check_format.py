#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Fails when a C or C++ file of the project is not as clang-format makes it.

The style is VTK's (the project's .clang-format, Documentation/Development.md
"Code style"). Every *.h, *.c, *.cpp, *.cxx and *.hpp file under ROOT's
source folders is checked with `clang-format --dry-run --Werror`, which
reads the nearest .clang-format. clang-format's output differs between its
major versions: the check wants the one the project pins (Debian 12's 14),
and says so when another is found. Before checking, the checker is checked:
a sample in the project's style must pass and the same sample with K&R
braces must fail (its negative control).

Usage: check_format.py [--clang-format PATH] [--fix] ROOT
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

SOURCE_FOLDERS = ["Examples", "Filters", "Plugins", "Readers", "Representations", "Testing"]
EXTENSIONS = (".h", ".c", ".cpp", ".cxx", ".hpp")
PINNED_MAJOR = 14

GOOD_SAMPLE = """int Twice(int value)
{
  if (value > 0)
  {
    return 2 * value;
  }
  return 0;
}
"""
BAD_SAMPLE = """int Twice(int value) {
  if (value > 0) {
    return 2 * value;
  }
  return 0;
}
"""


def sources(root):
    for folder in SOURCE_FOLDERS:
        for top, dirs, files in os.walk(os.path.join(root, folder)):
            dirs[:] = sorted(d for d in dirs if not d.startswith(".") and not d.startswith("build"))
            for name in sorted(files):
                if name.endswith(EXTENSIONS):
                    yield os.path.join(top, name)


def unformatted(clang_format, paths):
    """The paths clang-format would change (reading each one's .clang-format)."""
    bad = []
    for start in range(0, len(paths), 50):
        chunk = paths[start:start + 50]
        run = subprocess.run([clang_format, "--dry-run", "--Werror"] + chunk, capture_output=True, text=True)
        if run.returncode != 0:
            named = set(re.findall(r"^(.+?):\d+:\d+: error:", run.stderr, re.M))
            if not named:
                sys.exit("clang-format failed without naming a file:\n" + run.stderr)
            bad.extend(p for p in chunk if p in named)
    return bad


def self_check(clang_format, style_file):
    """The project's style passes the good sample and refuses the bad one."""
    with tempfile.TemporaryDirectory() as tmp:
        shutil.copy(style_file, os.path.join(tmp, ".clang-format"))
        good, bad = os.path.join(tmp, "good.cxx"), os.path.join(tmp, "bad.cxx")
        with open(good, "w") as f:
            f.write(GOOD_SAMPLE)
        with open(bad, "w") as f:
            f.write(BAD_SAMPLE)
        found = unformatted(clang_format, [good, bad])
        if found != [bad]:
            sys.exit("the format check is broken: it reported %s on samples where only bad.cxx is wrong" % found)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--clang-format", default=shutil.which("clang-format-14") or shutil.which("clang-format"))
    parser.add_argument("--fix", action="store_true", help="format the files in place instead")
    parser.add_argument("root")
    args = parser.parse_args()
    if not args.clang_format:
        sys.exit("clang-format not found: apt install clang-format (./raysuite.sh build installs it)")
    version = subprocess.run([args.clang_format, "--version"], capture_output=True, text=True).stdout
    major = re.search(r"version (\d+)", version)
    if not major or int(major.group(1)) != PINNED_MAJOR:
        sys.exit("clang-format %d wanted (Debian 12's), found: %s" % (PINNED_MAJOR, version.strip()))
    style_file = os.path.join(args.root, ".clang-format")
    if not os.path.isfile(style_file):
        sys.exit("no .clang-format in " + args.root)
    self_check(args.clang_format, style_file)
    paths = list(sources(args.root))
    if args.fix:
        subprocess.run([args.clang_format, "-i"] + paths, check=True)
        return 0
    bad = unformatted(args.clang_format, paths)
    for path in bad:
        print("not formatted: %s" % os.path.relpath(path, args.root))
    if bad:
        print("%d of %d files differ from clang-format; fix with: %s --fix %s"
              % (len(bad), len(paths), sys.argv[0], args.root))
        return 1
    print("%d files formatted as .clang-format says" % len(paths))
    return 0


if __name__ == "__main__":
    sys.exit(main())
