#!/usr/bin/env bash
# Makes sure the two reverse proxies of docs/server.md exist for tests/server/deploy.test.ts, which
# checks the examples in deploy/ with `nginx -t` and `caddy validate`: Debian's `nginx-light` and
# `caddy`. Installs them when missing and we are root (CI); otherwise says that those checks will be
# skipped. Never fails: without them the checks are counted as skipped, not passed.
set -uo pipefail
missing=()
command -v nginx >/dev/null || [ -x /usr/sbin/nginx ] || missing+=(nginx-light)
command -v caddy >/dev/null || missing+=(caddy)
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null; then
  echo "reverse proxies not found: installing Debian packages ${missing[*]} (apt-get install -y ${missing[*]})" >&2
  if (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}") >&2; then exit 0; fi
  echo "warning: could not install ${missing[*]}: the proxy checks of tests/server/deploy.test.ts will be skipped" >&2
  exit 0
fi
echo "warning: ${missing[*]} not installed (sudo apt-get install ${missing[*]}): the proxy checks of tests/server/deploy.test.ts will be skipped" >&2
exit 0
