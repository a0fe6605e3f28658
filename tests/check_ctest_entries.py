#!/usr/bin/env python3
"""Fail if any registered ctest entry would run no test.

Lists every entry with `ctest -N -V` in the build directory given as the only argument, takes each
entry's command line ("Test command: ..."), and, for every Catch2 binary, asks it which test cases
the entry's test spec selects (`BINARY --list-test-names-only SPEC`). An entry whose spec selects
nothing would report "No tests ran" (and, without `--warn=NoTests`, pass): that is a failure here, as is
an entry that does not carry `--warn=NoTests` (or `-w NoTests`), and finding no entries at all.
"""
import os
import re
import shlex
import subprocess
import sys


def main() -> int:
    args = sys.argv[1:]
    # Tools that probe ctest entries the way Catch2 binaries answer (`ENTRY --list-test-names-only`,
    # as the before-stop hook does) get the one check this entry runs.
    if args == ["--list-test-names-only"]:
        print("every_entry_matches_a_test_case")
        return 0
    # The build directory as `--build-dir=DIR` (how tests/CMakeLists.txt registers it: an entry whose
    # only bare argument would be read as a test spec by such tools) or as the one argument.
    if len(args) == 1 and args[0].startswith("--build-dir="):
        build = args[0][len("--build-dir="):]
    elif len(args) == 1 and not args[0].startswith("-"):
        build = args[0]
    else:
        print("usage: check_ctest_entries.py --build-dir=BUILD_DIR | BUILD_DIR | --list-test-names-only", file=sys.stderr)
        return 2
    listing = subprocess.run(["ctest", "-N", "-V"], cwd=build, capture_output=True, text=True)
    if listing.returncode != 0:
        print("ctest -N -V failed:\n" + listing.stdout + listing.stderr, file=sys.stderr)
        return 1
    this = os.path.realpath(__file__)
    entries = 0
    checked = 0
    problems = []
    binaries = set()
    for line in listing.stdout.splitlines():
        m = re.search(r"Test command: (.*)$", line)
        if not m:
            continue
        entries += 1
        argv = [a for a in shlex.split(m.group(1), posix=True) if a != ""]
        if not argv:
            problems.append("entry with no command (its binary is not built?): " + line.split(":")[0])
            continue
        if any(os.path.realpath(a) == this for a in argv):
            continue  # this check itself
        exe = argv[0]
        if exe.endswith((".sh", ".py")) and os.path.realpath(exe).startswith(os.path.dirname(this) + os.sep):
            # A test script of this suite (tests/install/run.sh, tests/schema/check_schema.py, run
            # with no arguments): one check, run whole, that answers
            # --list-test-names-only with its name; its exit status is the result.
            r = subprocess.run([exe, "--list-test-names-only"], capture_output=True, text=True)
            if r.returncode != 0 or not r.stdout.strip():
                problems.append("test script does not name its check: " + m.group(1))
            continue
        if os.path.basename(exe).startswith("python") or os.path.basename(exe) in ("cmake", "ctest", "sh", "bash"):
            problems.append("entry is not a Catch2 binary (teach check_ctest_entries.py about it): " + m.group(1))
            continue
        # catch_discover_tests puts the spec right after the binary, then EXTRA_ARGS.
        if len(argv) < 2 or argv[1].startswith("-"):
            problems.append("no test spec: " + m.group(1))
            continue
        spec, rest = argv[1], argv[2:]
        binaries.add(exe)
        if "--warn=NoTests" not in rest and not any(
                rest[i] in ("-w", "--warn") and rest[i + 1] == "NoTests" for i in range(len(rest) - 1)):
            problems.append("runs without --warn=NoTests: " + m.group(1))
        r = subprocess.run([exe, "--list-test-names-only", spec], capture_output=True, text=True)
        checked += 1
        if not r.stdout.strip():
            problems.append("spec matches no test case: " + exe + " " + shlex.quote(spec))
    # Names that ctest or Catch2 would split or read as a pattern are not allowed at all: `;` splits a
    # name into several entries, `,` is "or" in a Catch2 spec, and a leading `[`, `~`, `*`, `\\` or a
    # trailing `*` is a tag, negation, wildcard or escape.
    for exe in sorted(binaries):
        r = subprocess.run([exe, "--list-test-names-only"], capture_output=True, text=True)
        for name in r.stdout.splitlines():
            if re.search(r"[,;]", name) or re.match(r"[\[\]~*\\]", name) or name.endswith("*"):
                problems.append("test name with a Catch2 or ctest separator: " + exe + ": " + name)
    if entries == 0 or checked == 0:
        problems.append("no ctest entries found in " + build)
    for p in problems:
        print(p)
    print(f"{checked} Catch2 entries checked, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
