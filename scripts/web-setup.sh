#!/usr/bin/env bash
# Prepares the browser test (tests/web.rs): the wasm target, wasm-bindgen-cli at exactly
# Cargo.lock's wasm-bindgen version (built from source with cargo install), playwright-core
# (npm; it drives Debian's /usr/bin/chromium, it downloads no browser) under
# target/web-node, and the site in dist/ (scripts/build-web.sh). Idempotent: what is there
# already at the right version is kept.
set -euo pipefail
cd "$(dirname "$0")/.."

PLAYWRIGHT_CORE_VERSION=1.66.0

rustup target add wasm32-unknown-unknown
want=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
have=$(wasm-bindgen --version 2>/dev/null | awk '{ print $2 }' || true)
if [[ "$have" != "$want" ]]; then
  cargo install wasm-bindgen-cli --version "$want" --force
fi

for tool in node npm; do
  command -v "$tool" >/dev/null || { echo "web-setup.sh: $tool not found (Debian: apt-get install nodejs npm)" >&2; exit 1; }
done
[[ -x /usr/bin/chromium ]] || { echo "web-setup.sh: /usr/bin/chromium not found (Debian: apt-get install chromium)" >&2; exit 1; }
pkg=target/web-node/node_modules/playwright-core/package.json
if [[ ! -f $pkg ]] || ! grep -q "\"version\": \"$PLAYWRIGHT_CORE_VERSION\"" "$pkg"; then
  mkdir -p target/web-node
  # PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD: the test uses Debian's chromium, never a download.
  PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm install --prefix target/web-node --no-audit --no-fund \
    --no-save "playwright-core@$PLAYWRIGHT_CORE_VERSION"
fi

bash scripts/build-web.sh
