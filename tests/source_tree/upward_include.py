#!/usr/bin/env python3
"""Shows that an upward #include fails the build (issue 27): builds the probe target
sdfc_layering_probe (tests/source_tree/upward_include_probe.cpp, a file of the passes layer that
includes the evaluator's header, one layer up) and passes only when the compiler refuses it for that
include: "eval/eval.h: No such file or directory". A probe that compiled, or failed for another
reason, fails this test.

usage: upward_include.py --build-dir=DIR
"""
import subprocess
import sys


def main():
    if sys.argv[1:] == ['--list-test-names-only']:  # how tools probe ctest entries
        print('an_upward_include_fails_the_build')
        return 0
    dirs = [a[len('--build-dir='):] for a in sys.argv[1:] if a.startswith('--build-dir=')]
    if len(dirs) != 1:
        print(__doc__)
        return 2
    r = subprocess.run(['cmake', '--build', dirs[0], '--target', 'sdfc_layering_probe'], capture_output=True, text=True)
    out = r.stdout + r.stderr
    if r.returncode == 0:
        print('the probe compiled: a passes-layer file could include eval/eval.h')
        return 1
    if 'eval/eval.h: No such file or directory' not in out:
        print('the probe failed, but not for its upward include:\n' + out[-4000:])
        return 1
    print('the passes layer cannot include eval/eval.h: the build refused it')
    return 0


if __name__ == '__main__':
    sys.exit(main())
