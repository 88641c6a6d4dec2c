#!/usr/bin/env python3
"""Checks that the project's layers point one way: no part includes or links
a part above it.

Usage: tools/check_layers.py [ROOT]   (default: the checkout this file is in)

The parts, bottom up (each may use the ones it lists, and itself):

  proto             the generated wire and file messages (molecube/v1/*.pb.h)
  common            the model, codecs and utilities
  worker/sim        the simulator, its controllers and tasks, the replay
  worker            the worker process: transport, service, molecube-sim
  master/evolution  the genetic operators and search algorithms (no physics)
  master/store      run.db; run_creatures.h is its read-only API
  master/dispatch   the worker pool
  master/campaign   statistics across seeds, the campaign report
  master/dashboard  the HTTP dashboard
  master            the master process (runs, campaigns, serve)
  viewer            molecube-view: draws worker/sim's replays, picks creatures
                    through master/store/run_creatures.h only
  python            the Python package's module: the simulator, the configs and
                    (for a MAP-Elites archive) the run store

Two checks, both over the sources as written: every #include "..." of the
C++ files under common/ worker/ master/ viewer/ python/, and every
target_link_libraries of their CMakeLists.txt. Prints each violation as
FILE:LINE and exits 1 when there is one. The test Layers.PointOneWay runs it
on the checkout, and on a copy with a violation added, which must fail.
"""
import os
import re
import sys

# part -> the parts (or single headers) it may use besides itself.
ALLOWED = {
    "proto": [],
    "common": ["proto"],
    "worker/sim": ["proto", "common"],
    "worker": ["proto", "common", "worker/sim"],
    "master/evolution": ["proto", "common"],
    "master/store": ["proto", "common", "master/evolution"],
    "master/dispatch": ["proto", "common", "master/evolution"],
    "master/campaign": ["proto", "common", "master/evolution", "master/store"],
    "master/dashboard": ["proto", "common", "master/evolution", "master/store", "master/dispatch"],
    "master": ["proto", "common", "master/evolution", "master/store", "master/dispatch",
               "master/campaign", "master/dashboard"],
    "viewer": ["proto", "common", "worker/sim", "master/store/run_creatures.h"],
    "python": ["proto", "common", "worker/sim", "master/evolution", "master/store"],
}

# CMake targets -> their part.
TARGETS = {
    "molecube_proto": "proto",
    "molecube_model": "common",
    "molecube_codec": "common",
    "molecube_kinds": "common",
    "molecube_sim": "worker/sim",
    "molecube_sim_core": "worker/sim",
    "molecube_sim_kinds": "worker/sim",
    "molecube_export": "worker/sim",
    "molecube_mujoco": "worker/sim",
    "molecube_mujoco_library": "worker/sim",
    "molecube_worker": "worker",
    "molecube-sim": "worker",
    "molecube_sim_command": "worker",
    "molecube-worker": "worker",
    "molecube_evolution": "master/evolution",
    "molecube_evolution_core": "master/evolution",
    "molecube_algorithms": "master/evolution",
    "molecube_store": "master/store",
    "molecube_dispatch": "master/dispatch",
    "molecube_campaign": "master/campaign",
    "molecube_dashboard": "master/dashboard",
    "molecube_master": "master",
    "molecube-master": "master",
    "molecube_viewer": "viewer",
    "molecube-view": "viewer",
    "molecube_view_command": "viewer",
    "_molecube": "python",
}
# A part whose read-only API is one header may be linked for it.
LINKABLE_FOR = {"master/store/run_creatures.h": "master/store"}

SOURCE_DIRS = ["common", "worker", "master", "viewer", "python"]


def part_of(path):
    """The part a source path (relative to the root) belongs to, or None."""
    if path.startswith("molecube/"):
        return "proto"
    best = None
    for part in ALLOWED:
        if (path == part or path.startswith(part + "/")) and (best is None or len(part) > len(best)):
            best = part
    return best


def may_use(user, used_path, used_part):
    if used_part == user:
        return True
    allowed = ALLOWED[user]
    return used_part in allowed or used_path in allowed


def check_includes(root):
    problems = []
    for top in SOURCE_DIRS:
        for dirpath, _, files in os.walk(os.path.join(root, top)):
            for name in sorted(files):
                if not name.endswith((".cc", ".h")):
                    continue
                path = os.path.join(dirpath, name)
                rel = os.path.relpath(path, root)
                user = part_of(rel)
                with open(path, encoding="utf-8") as f:
                    for number, line in enumerate(f, 1):
                        m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
                        if not m:
                            continue
                        included = m.group(1)
                        used = part_of(included)
                        if used is None or user is None or may_use(user, included, used):
                            continue
                        problems.append(f"{rel}:{number}: {user} includes {included} ({used}), "
                                        f"which it may not use; {user} may use "
                                        f"{', '.join(ALLOWED[user])}")
    return problems


def check_links(root):
    problems = []
    linkable = {part: [LINKABLE_FOR.get(a, a) for a in allowed] for part, allowed in ALLOWED.items()}
    for top in SOURCE_DIRS:
        for dirpath, _, files in os.walk(os.path.join(root, top)):
            if "CMakeLists.txt" not in files:
                continue
            path = os.path.join(dirpath, "CMakeLists.txt")
            rel = os.path.relpath(path, root)
            with open(path, encoding="utf-8") as f:
                text = f.read()
            for m in re.finditer(r"target_link_libraries\s*\(([^)]*)\)", text):
                words = re.sub(r"#[^\n]*", "", m.group(1)).split()
                if not words or words[0] not in TARGETS:
                    continue
                user = TARGETS[words[0]]
                line = text.count("\n", 0, m.start()) + 1
                # Plain names, and names inside generator expressions
                # ("$<LINK_LIBRARY:WHOLE_ARCHIVE,molecube_sim_tasks>").
                used_names = [n for w in words[1:] for n in re.findall(r"molecube[\w-]*", w)]
                for word in used_names:
                    used = TARGETS.get(word)
                    if used is None or used == user or used in linkable[user]:
                        continue
                    problems.append(f"{rel}:{line}: {words[0]} ({user}) links {word} ({used}), "
                                    f"which it may not use")
    return problems


def main():
    if len(sys.argv) > 1 and sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    problems = check_includes(root) + check_links(root)
    for p in problems:
        print(p)
    if problems:
        print(f"check_layers: {len(problems)} uses of a part outside the user's layers", file=sys.stderr)
        return 1
    print("check_layers: every include and link points down")
    return 0


if __name__ == "__main__":
    sys.exit(main())
