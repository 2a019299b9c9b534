# Sourced by the browser tests: skips (exit 77) without Debian's Chromium,
# fails without playwright-core, and sets `here` (tests/browser) and `root`.
here="$(cd "$(dirname "${BASH_SOURCE[1]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
if [ ! -x /usr/bin/chromium ]; then
  echo "SKIP: /usr/bin/chromium is not installed (scripts/setup.sh installs Debian's chromium)"
  exit 77
fi
if [ ! -f "$here/node_modules/playwright-core/package.json" ]; then
  echo "FAIL: playwright-core is missing from tests/browser/node_modules: run scripts/setup.sh"
  exit 1
fi
