#!/usr/bin/env python3
"""Checks every #include of the compiler's layers against the layers' links (issue 27).

The layers are the sdfc_layer(NAME ... LINKS ...) calls of compiler/CMakeLists.txt, read from that file
(the one table: the build gives each layer an include directory of its own, and this script checks
what the build cannot see, e.g. a layer including a header of a layer it links only indirectly is
fine, one it does not reach at all is not). A file may include headers of its own layer and of every
layer its layer reaches through LINKS. Exits 1 naming each include that breaks the order, and fails
too when it checked no include at all.

usage: layers.py --source-dir=DIR [--self-test]
"""
import os
import re
import sys


def read_layers(cmake_text):
    layers = {}
    for m in re.finditer(r'^\s*sdfc_layer\((\w+)(.*?)\)$', cmake_text, re.S | re.M):
        name, rest = m.group(1), m.group(2)
        links = []
        lm = re.search(r'\bLINKS\b(.*?)(\bPRIVATE_LINKS\b|\bENTRIES\b|\bSOURCES\b|$)', rest, re.S)
        if lm:
            links = [t[len('sdfc_'):] for t in lm.group(1).split() if t.startswith('sdfc_')]
        layers[name] = links
    return layers


def reach(layers):
    out = {}
    for name in layers:
        seen, frontier = set(), [name]
        while frontier:
            n = frontier.pop()
            for d in layers.get(n, []):
                if d not in seen:
                    seen.add(d)
                    frontier.append(d)
        out[name] = seen
    return out


def layer_of_file(rel, layers):
    parts = rel.split('/')
    if parts[0] != 'compiler':
        return None
    if len(parts) == 2:
        return 'driver' if parts[1].startswith('driver.') else None
    return parts[1] if parts[1] in layers else None


def layer_of_include(inc, layers):
    if inc == 'driver.h':
        return 'driver'
    if inc == 'kind_ids.h':
        return 'catalogue'
    head = inc.split('/')[0]
    return head if head in layers and '/' in inc else '?'


def check(files, layers):
    """files: {relative path: text}. Returns (problems, includes checked)."""
    reaches = reach(layers)
    problems, checked = [], 0
    for rel, text in sorted(files.items()):
        layer = layer_of_file(rel, layers)
        if layer is None:
            continue
        for line_no, line in enumerate(text.split('\n'), 1):
            m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
            if not m:
                continue
            checked += 1
            target = layer_of_include(m.group(1), layers)
            if target == '?':
                problems.append(f'{rel}:{line_no}: includes "{m.group(1)}", which is in no compiler layer')
            elif target != layer and target not in reaches[layer]:
                problems.append(f'{rel}:{line_no}: the {layer} layer includes "{m.group(1)}" of the {target} layer, '
                                f'which {layer} does not link (its links: {", ".join(sorted(reaches[layer])) or "none"})')
    return problems, checked


def main():
    if sys.argv[1:] == ['--list-test-names-only']:  # how tools probe ctest entries (tests/check_ctest_entries.py)
        print('includes_follow_the_layer_links')
        return 0
    roots = [a[len('--source-dir='):] for a in sys.argv[1:] if a.startswith('--source-dir=')]
    if len(roots) != 1:
        print(__doc__)
        return 2
    root = roots[0]
    layers = read_layers(open(os.path.join(root, 'compiler', 'CMakeLists.txt')).read())
    if len(layers) < 5:
        print(f'layers.py: found {len(layers)} sdfc_layer calls in compiler/CMakeLists.txt; expected the layers')
        return 1
    if '--self-test' in sys.argv:
        # An upward include must be found, a downward one not.
        bad, n = check({'compiler/passes/x.cpp': '#include "eval/eval.h"\n'}, layers)
        good, m = check({'compiler/eval/x.cpp': '#include "passes/pass.h"\n'}, layers)
        ok = len(bad) == 1 and not good and n == 1 and m == 1
        print('layers.py self-test:', 'passed' if ok else f'FAILED (upward: {bad}, downward: {good})')
        return 0 if ok else 1
    files = {}
    for dirpath, _, names in os.walk(os.path.join(root, 'compiler')):
        for n in names:
            if n.endswith(('.h', '.cpp')):
                path = os.path.join(dirpath, n)
                files[os.path.relpath(path, root)] = open(path, encoding='utf-8').read()
    problems, checked = check(files, layers)
    # Every folder of compiler/ is a layer (or the CLI on top): a folder the table misses would go unchecked.
    for rel in sorted(files):
        parts = rel.split('/')
        if len(parts) > 2 and parts[1] not in layers and parts[1] != 'cli':
            problems.append(f'{rel}: compiler/{parts[1]} is no layer of compiler/CMakeLists.txt (no sdfc_layer({parts[1]} ...))')
    for p in problems:
        print(p)
    if checked == 0:
        print('layers.py: checked no #include at all')
        return 1
    print(f'layers.py: {checked} includes of {len(files)} files checked against {len(layers)} layers: '
          f'{len(problems)} out of order')
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())
