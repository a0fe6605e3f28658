#!/usr/bin/env python3
"""The JSON Schema (spec/scene.schema.json) against the compiler, with an independent validator
(python3-jsonschema, Draft 2020-12).

Every file in tests/schema/valid/, every example and every golden feature scene must be accepted by
both; every file in tests/schema/invalid/ rejected by both (sdfc compile exits 1); every file in
tests/schema/beyond-schema/ is rejected by the compiler for a rule a schema cannot state (a name that
must refer to a declared param, one number bounded by another) and accepted by the schema: if the
schema starts rejecting one, move it to invalid/. A scene nested 50 deep validates at once (jsonschema recurses in Python, so not deeper): the
node schema dispatches on "op" (if/then), where oneOf over the kinds took 35 s at depth 12.
Exits 1 on any disagreement, naming each file."""
import argparse
import glob
import json
import os
import subprocess
import sys
import time

if sys.argv[1:2] == ["--list-test-names-only"]:  # tests/check_ctest_entries.py asks what this checks
    print("validator_and_compiler_agree")
    sys.exit(0)

# ctest runs it with no arguments (sdfc from SDFC_BINARY, the source tree this file is in).
here_source = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("--sdfc", default=os.environ.get("SDFC_BINARY", os.path.join(here_source, "build", "sdfc")))
parser.add_argument("--source-dir", default=here_source)
args = parser.parse_args()

try:
    from jsonschema import Draft202012Validator
except ImportError:
    print("python3-jsonschema is not installed: bash scripts/install-deps.sh --with-tests installs it", file=sys.stderr)
    sys.exit(1)

src = args.source_dir
with open(os.path.join(src, "spec", "scene.schema.json")) as f:
    schema = json.load(f)
Draft202012Validator.check_schema(schema)
validator = Draft202012Validator(schema)


def compiler_accepts(path):
    r = subprocess.run([args.sdfc, "compile", path, "-o", "/dev/null"], capture_output=True, text=True)
    if r.returncode not in (0, 1):
        print(f"{path}: sdfc compile exited {r.returncode}: {r.stderr.strip()}")
        return None
    return r.returncode == 0, r.stderr.strip()


def first_schema_error(doc):
    e = next(iter(validator.iter_errors(doc)), None)
    return "" if e is None else f"{'/'.join(str(p) for p in e.absolute_path)}: {e.message[:200]}"


groups = [
    ("valid", sorted(glob.glob(os.path.join(src, "tests", "schema", "valid", "*.json")))
     + sorted(glob.glob(os.path.join(src, "examples", "*.json")))
     + sorted(glob.glob(os.path.join(src, "tests", "golden", "*.json"))), True, True),
    ("invalid", sorted(glob.glob(os.path.join(src, "tests", "schema", "invalid", "*.json"))), False, False),
    ("beyond-schema", sorted(glob.glob(os.path.join(src, "tests", "schema", "beyond-schema", "*.json"))), True, False),
]
failures = 0
checked = 0
for name, paths, schema_wants, compiler_wants in groups:
    if not paths:
        print(f"no files for the {name} group")
        failures += 1
    for path in paths:
        with open(path) as f:
            doc = json.load(f)
        checked += 1
        schema_ok = validator.is_valid(doc)
        compiled = compiler_accepts(path)
        if compiled is None:
            failures += 1
            continue
        compiler_ok, message = compiled
        if schema_ok != schema_wants or compiler_ok != compiler_wants:
            failures += 1
            why = first_schema_error(doc) if not schema_ok else "(accepted)"
            print(f"{path} ({name}): the schema {'accepts' if schema_ok else 'rejects'} it {why}; "
                  f"the compiler {'accepts' if compiler_ok else 'rejects'} it {message[:200]}")

# Linear time: 50 nested translates around a sphere (oneOf over the kinds tried every kind at every level).
deep = {"op": "sphere", "radius": 1}
for _ in range(50):
    deep = {"op": "translate", "offset": [0.1, 0, 0], "child": deep}
start = time.monotonic()
deep_ok = validator.is_valid({"version": 1, "root": deep})
seconds = time.monotonic() - start
if not deep_ok:
    print("the 50-deep scene is rejected by the schema")
    failures += 1
print(f"{checked} files checked, {failures} disagreements; the 50-deep scene validated in {seconds:.2f} s")
sys.exit(1 if failures else 0)
