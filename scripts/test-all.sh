#!/usr/bin/env bash
# Runs every test suite emoface has: lint, types, unit tests (vitest), browser tests (Playwright via
# playwright-core and Debian's chromium), and the Python analysis tests when analysis/ exists.
# Prints one closing line "tests: N passed, N failed, N skipped" over all suites (skipped: e.g. the
# server tests on PostgreSQL where it is not installed; never counted as passed).
set -uo pipefail
cd "$(dirname "$0")/.."
mkdir -p .cache
fail=0
passed=0
failed=0
skipped=0

count() { # $1 = vitest JSON report
  [ -f "$1" ] || return 0
  local p f s
  p=$(node -e "const r=require('./$1');console.log(r.numPassedTests??0)" 2>/dev/null || echo 0)
  f=$(node -e "const r=require('./$1');console.log((r.numFailedTests??0))" 2>/dev/null || echo 0)
  s=$(node -e "const r=require('./$1');console.log((r.numPendingTests??0)+(r.numTodoTests??0))" 2>/dev/null || echo 0)
  passed=$((passed + p)); failed=$((failed + f)); skipped=$((skipped + s))
}

step() { echo; echo "== $*"; }

# A fresh clone's first run must be green and skip nothing: everything the suites need from outside
# is fetched here, before any suite starts (the unit tests include browser checks, tests/lib/pack.test.ts).
step "prerequisites (chromium, PostgreSQL, nginx and caddy, the MakeHuman CC0 wheel, the analysis venv)"
bash scripts/ensure-chromium.sh || exit 1
bash scripts/ensure-postgres.sh
bash scripts/ensure-proxies.sh
wheel=.cache/anny/anny-0.6.2-py3-none-any.whl
if [ ! -f "$wheel" ]; then
  mkdir -p .cache/anny
  if timeout 300 python3 -m pip download --no-deps --quiet --disable-pip-version-check anny==0.6.2 -d .cache/anny; then
    echo "fetched $wheel"
  else
    echo "warning: the package registry is not reachable: could not fetch anny 0.6.2 (pip download anny==0.6.2); tests/rig-build.test.ts will be skipped" >&2
  fi
fi

# The analysis venv too: the Psych-DS and jsPsych checks in the unit and browser suites cross-check
# with the Python package, and skip those checks without it.
if [ -f analysis/pyproject.toml ]; then
  bash -c 'source analysis/_venv.sh' || { echo "error: could not set up analysis/.venv (see above)" >&2; fail=1; }
fi

step "lint (eslint + prettier)"
npx eslint . || fail=1
npx prettier --check . >/dev/null || { npx prettier --check . ; fail=1; }

step "typecheck (tsc --noEmit)"
npx tsc --noEmit || fail=1

step "unit tests (vitest)"
rm -f .cache/vitest-unit.json
npx vitest run --reporter=default --reporter=json --outputFile.json=.cache/vitest-unit.json || fail=1
count .cache/vitest-unit.json

if compgen -G "tests/e2e/*.test.ts" >/dev/null; then
  step "browser tests (playwright-core + chromium)"
  rm -f .cache/vitest-e2e.json
  npx vitest run --config vitest.e2e.config.ts --reporter=default --reporter=json --outputFile.json=.cache/vitest-e2e.json || fail=1
  count .cache/vitest-e2e.json
fi

if [ -f analysis/pyproject.toml ]; then
  step "analysis tests (pytest)"
  bash analysis/run-tests.sh || fail=1
  if [ -f .cache/pytest-counts.txt ]; then
    read -r p f < .cache/pytest-counts.txt
    passed=$((passed + p)); failed=$((failed + f))
  fi
fi

echo
if [ "$fail" -ne 0 ] && [ "$failed" -eq 0 ]; then failed=1; fi
echo "tests: $passed passed, $failed failed, $skipped skipped"
exit "$fail"
