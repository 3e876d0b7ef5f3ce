#!/usr/bin/env bash
# Makes sure PostgreSQL's server binaries exist for the server tests on PostgreSQL (vitest project
# `postgres`: a throwaway cluster, src/server/pg-cluster.ts): Debian's `postgresql` package. Installs
# it when missing and we are root (CI); otherwise says that those tests will be skipped. Never fails:
# without PostgreSQL the tests are counted as skipped, not passed.
set -uo pipefail
if [ -n "${EMOFACE_PG_BIN:-}" ] && [ -x "$EMOFACE_PG_BIN/initdb" ]; then exit 0; fi
if compgen -G "/usr/lib/postgresql/*/bin/initdb" >/dev/null; then exit 0; fi
if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null; then
  echo "PostgreSQL not found: installing Debian package 'postgresql' (apt-get install -y postgresql)" >&2
  if (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq postgresql) >&2; then exit 0; fi
  echo "warning: could not install the Debian package 'postgresql': the server tests on PostgreSQL will be skipped" >&2
  exit 0
fi
echo "warning: PostgreSQL is not installed (sudo apt-get install postgresql): the server tests on PostgreSQL will be skipped" >&2
exit 0
