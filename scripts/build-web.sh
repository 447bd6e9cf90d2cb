#!/usr/bin/env bash
# Builds the studio's static site into dist/ (hexevo.js, hexevo_bg.wasm, index.html,
# worker.js: the page's GA worker, the same module):
#
#   cargo build --target wasm32-unknown-unknown --release   (the hexevo binary's page entry)
#   wasm-bindgen --target web                                (JS glue; must equal Cargo.lock's)
#   web/index.html                                           (the page)
#
# Needs: rustup target add wasm32-unknown-unknown; cargo install wasm-bindgen-cli --version
# <the wasm-bindgen version in Cargo.lock> (scripts/web-setup.sh does both). Serve dist/ with
# `hexevo serve-web` (127.0.0.1:8080) or any static file server; host it anywhere.
set -euo pipefail
cd "$(dirname "$0")/.."

want=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
if [[ -z "$want" ]]; then
  echo "build-web.sh: Cargo.lock names no wasm-bindgen version" >&2
  exit 1
fi
if ! command -v wasm-bindgen >/dev/null; then
  echo "build-web.sh: wasm-bindgen not found; install it with: cargo install wasm-bindgen-cli --version $want" >&2
  exit 1
fi
have=$(wasm-bindgen --version | awk '{ print $2 }')
if [[ "$have" != "$want" ]]; then
  echo "build-web.sh: wasm-bindgen $have is installed, Cargo.lock has $want; install the same: cargo install wasm-bindgen-cli --version $want --force" >&2
  exit 1
fi

cargo build --target wasm32-unknown-unknown --release --bin hexevo
wasm=target/wasm32-unknown-unknown/release/hexevo.wasm

rm -rf dist.tmp
mkdir -p dist.tmp
wasm-bindgen --target web --no-typescript --out-dir dist.tmp --out-name hexevo "$wasm"
# No wasm-opt: Debian 12's binaryen (108) writes a module that Chromium refuses at start-up
# ("WebAssembly.Table.set(): Argument 1 is invalid for table"), seen in the browser test.
opt="no wasm-opt: Debian's binaryen 108 breaks the module"
cp web/index.html dist.tmp/index.html
cp web/worker.js dist.tmp/worker.js
rm -rf dist
mv dist.tmp dist
size=$(stat -c %s dist/hexevo_bg.wasm)
gz=$(gzip -9 -c dist/hexevo_bg.wasm | wc -c)
echo "dist/: hexevo_bg.wasm $(awk -v b="$size" 'BEGIN { printf "%.1f", b / 1e6 }') MB ($opt; $(awk -v b="$gz" 'BEGIN { printf "%.1f", b / 1e6 }') MB gzipped); serve it with: hexevo serve-web"
