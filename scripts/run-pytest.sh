#!/usr/bin/env bash
# The Python package's tests (python/tests, docs/python.md) with Debian's
# pytest, against the build in $1 (default build/). pytest exits 5 when it
# collects no test (e.g. a -k filter matching nothing): that is reported
# and passes, so that it does not fail `make test` (and .ci/run) by itself;
# every other non-zero exit is passed on.
set -uo pipefail
cd "$(dirname "$0")/.."
build="$(cd "${1:-build}" && pwd)"
shift || true
SHEARZONE_BUILD="$build" /usr/bin/python3 -m pytest -p no:cacheprovider -q python/tests "$@"
rc=$?
if [ "$rc" -eq 5 ]; then
  echo "run-pytest: pytest collected no tests (exit 5): nothing to fail"
  exit 0
fi
exit "$rc"
