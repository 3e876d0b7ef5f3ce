# Sourced by run-tests.sh and analyze.sh: creates or reuses analysis/.venv and installs the
# package (editable, with the test extra) only when pyproject.toml changed since the last install.
set -euo pipefail
ANALYSIS_DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
VENV="$ANALYSIS_DIR/.venv"
PY="${PYTHON:-}"
if [ -z "$PY" ]; then
  for c in python3.11 python3; do
    if command -v "$c" >/dev/null 2>&1; then PY="$c"; break; fi
  done
fi
[ -n "$PY" ] || { echo "emoface-analysis: python3.11 not found" >&2; exit 1; }
if [ ! -x "$VENV/bin/python" ]; then
  echo "emoface-analysis: creating $VENV" >&2
  "$PY" -m venv "$VENV"
fi
STAMP="$VENV/.installed-hash"
HASH="$(cat "$ANALYSIS_DIR/pyproject.toml" | sha256sum | cut -d' ' -f1)"
if [ ! -f "$STAMP" ] || [ "$(cat "$STAMP")" != "$HASH" ]; then
  echo "emoface-analysis: installing dependencies into $VENV (first use or pyproject.toml changed)" >&2
  "$VENV/bin/python" -m pip install --disable-pip-version-check -q --upgrade pip >&2
  "$VENV/bin/python" -m pip install --disable-pip-version-check -q -e "$ANALYSIS_DIR[test]" >&2
  echo "$HASH" > "$STAMP"
fi
export MPLBACKEND=Agg
