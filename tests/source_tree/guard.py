#!/usr/bin/env python3
"""Tests write under the build tree only: fail if the suite changed the source tree.

Two ctest entries run this script, a fixture around every other entry (tests/CMakeLists.txt):
SDFC_TREE_GUARD=snapshot, first, records every file of the source tree that git does not ignore,
with its size and modification time, into SDFC_TREE_SNAPSHOT; SDFC_TREE_GUARD=compare, last, lists
the same again and fails naming each file that appeared, vanished or changed in between (issue 26:
`bounds_cli_test/`, a test's output, had been committed at the repository's root). Ignored paths
(build trees, fuzz corpora: .gitignore) are where tests write. Outside a git checkout every file but
the top-level build*/ folders is listed.
"""
import os
import subprocess
import sys


def listing(root: str) -> dict:
    files = []
    if os.path.isdir(os.path.join(root, ".git")):
        # Tracked files and untracked ones that are not ignored, NUL-separated (names may hold anything).
        out = subprocess.run(["git", "-C", root, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                             capture_output=True, check=True).stdout
        files = [f.decode("utf-8", "surrogateescape") for f in out.split(b"\0") if f]
    else:
        for top, dirs, names in os.walk(root):
            if top == root:
                dirs[:] = [d for d in dirs if not d.startswith("build")]
            files += [os.path.relpath(os.path.join(top, n), root) for n in names]
    state = {}
    for f in files:
        try:
            st = os.lstat(os.path.join(root, f))
            state[f] = [st.st_size, st.st_mtime_ns]
        except FileNotFoundError:
            state[f] = None  # tracked but deleted before the suite: still compared
    return state


def main() -> int:
    if sys.argv[1:] == ["--list-test-names-only"]:
        print("source_tree_unchanged")
        return 0
    mode = os.environ.get("SDFC_TREE_GUARD")
    root = os.environ.get("SDFC_SOURCE_DIR")
    snapshot = os.environ.get("SDFC_TREE_SNAPSHOT")
    if mode not in ("snapshot", "compare") or not root or not snapshot or sys.argv[1:]:
        print("guard.py: set SDFC_TREE_GUARD=snapshot|compare, SDFC_SOURCE_DIR and SDFC_TREE_SNAPSHOT", file=sys.stderr)
        return 2
    now = listing(root)
    if not now:
        print("guard.py: listed no file in " + root + ": nothing would be compared", file=sys.stderr)
        return 1
    if mode == "snapshot":
        with open(snapshot, "w", encoding="utf-8", errors="surrogateescape") as f:
            for name in sorted(now):
                f.write(repr([name, now[name]]) + "\n")
        print(f"source tree: {len(now)} files recorded")
        return 0
    import ast
    try:
        with open(snapshot, encoding="utf-8", errors="surrogateescape") as f:
            before = dict(ast.literal_eval(line) for line in f)
    except FileNotFoundError:
        print("guard.py: no snapshot at " + snapshot + " (the fixture's setup did not run)", file=sys.stderr)
        return 1
    changes = []
    for name in sorted(set(before) | set(now)):
        if name not in before:
            changes.append("new:     " + name)
        elif name not in now:
            changes.append("removed: " + name)
        elif before[name] != now[name]:
            changes.append("changed: " + name)
    print(f"source tree: {len(now)} files compared with the {len(before)} recorded before the suite")
    if changes:
        print("the test suite changed the source tree (tests write under the build tree only):")
        print("\n".join("  " + c for c in changes))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
