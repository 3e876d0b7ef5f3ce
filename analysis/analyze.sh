#!/usr/bin/env bash
# npm run analyze -- <subcommand> …: sets up analysis/.venv on first use, then runs emoface-analysis.
set -euo pipefail
source "$(dirname "$0")/_venv.sh"
exec "$VENV/bin/emoface-analysis" "$@"
