#!/usr/bin/env bash
# The analysis package's tests: sets up analysis/.venv when needed, runs pytest, and writes
# "PASSED FAILED" to .cache/pytest-counts.txt (repo root) for scripts/test-all.sh.
# Exits with pytest's status; "no tests collected" (pytest's 5) counts as a failure.
set -euo pipefail
source "$(dirname "$0")/_venv.sh"
ROOT="$(cd "$ANALYSIS_DIR/.." && pwd)"
mkdir -p "$ROOT/.cache"
REPORT="$ROOT/.cache/pytest-junit.xml"
rm -f "$REPORT" "$ROOT/.cache/pytest-counts.txt"
set +e
(cd "$ANALYSIS_DIR" && "$VENV/bin/python" -m pytest -p no:cacheprovider --junitxml="$REPORT" "$@")
rc=$?
set -e
"$VENV/bin/python" - "$REPORT" "$ROOT/.cache/pytest-counts.txt" <<'PY'
import sys, xml.etree.ElementTree as ET
from pathlib import Path
passed = failed = 0
try:
    root = ET.parse(sys.argv[1]).getroot()
    for s in ([root] if root.tag == "testsuite" else root.iter("testsuite")):
        t, f, e, sk = (int(s.get(k, 0)) for k in ("tests", "failures", "errors", "skipped"))
        passed += t - f - e - sk
        failed += f + e
except (OSError, ET.ParseError):
    failed = 1
Path(sys.argv[2]).write_text(f"{passed} {failed}\n")
PY
if [ "$rc" -eq 5 ]; then
  echo "analysis: pytest collected no tests" >&2
  echo "0 1" > "$ROOT/.cache/pytest-counts.txt"
  exit 1
fi
exit "$rc"
