#!/usr/bin/env bash
# Regenerates the golden GLSL files (tests/golden/*.glsl, tests/golden/examples/*.glsl) and the
# generated spec files after an intended change to the compiler's output. Review the diff before
# committing it.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --build build -j"$(nproc)" --target sdfc test_golden
SDFC_UPDATE_GOLDEN=1 build/test_golden >/dev/null
build/sdfc schema > spec/scene.schema.json
python3 - <<'PY'
import subprocess
table = subprocess.run(["build/sdfc", "catalogue", "--markdown"], check=True, capture_output=True, text=True).stdout
begin, end = "<!-- BEGIN GENERATED: sdfc catalogue --markdown -->\n", "<!-- END GENERATED -->"
text = open("spec/nodes.md").read()
head, rest = text.split(begin, 1)
_, tail = rest.split(end, 1)
open("spec/nodes.md", "w").write(head + begin + table + end + tail)
PY
git status --short tests/golden spec
