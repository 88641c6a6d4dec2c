#!/usr/bin/env python3
"""The longest functions and files of the project's C++ sources, by lines.

Usage: tools/longest.py [--top N] [DIR ...]   (default: common master worker viewer)

Function extents come from universal-ctags (--fields=+ne); a lambda counts as
part of the function that holds it. A review figure, not a rule the build
enforces: a function that reads well at 80 lines is fine.
"""
import argparse
import json
import os
import subprocess
import sys


def sources(dirs):
    for d in dirs:
        for root, _, files in os.walk(d):
            for f in sorted(files):
                if f.endswith((".cc", ".h")):
                    yield os.path.join(root, f)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--top", type=int, default=5)
    parser.add_argument("dirs", nargs="*", default=["common", "master", "worker", "viewer"])
    args = parser.parse_args()
    files = list(sources(args.dirs))
    if not files:
        sys.exit("longest.py: no .cc or .h file under " + " ".join(args.dirs))
    out = subprocess.run(
        ["ctags", "--output-format=json", "--fields=+ne", "--kinds-C++=f", "--language-force=C++", "-f", "-"]
        + files, check=True, capture_output=True, text=True).stdout
    functions = []
    for line in out.splitlines():
        tag = json.loads(line)
        if "end" in tag:
            scope = tag.get("scope", "")
            name = f"{scope}::{tag['name']}" if scope else tag["name"]
            functions.append((tag["end"] - tag["line"] + 1, f"{tag['path']}:{tag['line']}", name))
    functions.sort(reverse=True)
    sizes = []
    for f in files:
        with open(f, encoding="utf-8") as handle:
            sizes.append((sum(1 for _ in handle), f))
    sizes.sort(reverse=True)
    print("longest functions (lines):")
    for length, where, name in functions[: args.top]:
        print(f"  {length:5d}  {name}  ({where})")
    print("longest files (lines):")
    for length, f in sizes[: args.top]:
        print(f"  {length:5d}  {f}")


if __name__ == "__main__":
    main()
