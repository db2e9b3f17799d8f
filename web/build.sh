#!/usr/bin/env bash
# Builds the browser visualiser into web/dist/ (any static host can serve it):
#   cargo build --profile web --target wasm32-unknown-unknown --bin tiedarch, with +simd128
#   wasm-bindgen --target web --no-typescript (exactly the version in Cargo.lock)
#   wasm-opt -Oz (binaryen 132 from web/package-lock.json, if installed: 6.2 MB -> 5.8 MB)
# Nothing here downloads anything. Needs: rustup target add wasm32-unknown-unknown, and
#   cargo install wasm-bindgen-cli --version <the Cargo.lock version>   (no --locked)
# and, for the smaller wasm, `npm ci --prefix web` (binaryen compiled to JavaScript; about
# 3 min of Node.js per build). Debian's binaryen (wasm-opt 108) is too old: its output dies
# in the page with "WebAssembly.Table.set(): Argument 1 is invalid".
# Env: WASM_BINDGEN (path of the CLI, default: wasm-bindgen on PATH), WASM_OPT (default:
# web/node_modules/.bin/wasm-opt), CARGO_TARGET_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."

want=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
if [ -z "$want" ]; then
    echo "web/build.sh: no wasm-bindgen in Cargo.lock" >&2
    exit 1
fi
bindgen=${WASM_BINDGEN:-wasm-bindgen}
if ! command -v "$bindgen" >/dev/null; then
    echo "web/build.sh: $bindgen not found; install exactly the version in Cargo.lock:" >&2
    echo "    cargo install wasm-bindgen-cli --version $want" >&2
    exit 1
fi
have=$("$bindgen" --version | awk '{ print $2 }')
if [ "$have" != "$want" ]; then
    echo "web/build.sh: $bindgen is $have but Cargo.lock has wasm-bindgen $want; install the same:" >&2
    echo "    cargo install wasm-bindgen-cli --version $want" >&2
    exit 1
fi

target_dir=${CARGO_TARGET_DIR:-target}
# wasm SIMD (simd128: every current browser has it) for pulp, and so faer, whose wasm kernels
# are scalar without it; only the wasm32 target gets the flag, native builds are untouched.
CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="${CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS:-} -C target-feature=+simd128" \
    cargo build --profile web --target wasm32-unknown-unknown --bin tiedarch
wasm="$target_dir/wasm32-unknown-unknown/web/tiedarch.wasm"

out=web/dist
rm -rf "$out"
mkdir -p "$out"
"$bindgen" --target web --no-typescript --remove-name-section --remove-producers-section --out-dir "$out" --out-name tiedarch "$wasm"
bound="$out/tiedarch_bg.wasm"
bound_size=$(du -b "$bound" | cut -f1)
wasm_opt=${WASM_OPT:-web/node_modules/.bin/wasm-opt}
if [ -x "$wasm_opt" ]; then
    start=$(date +%s)
    "$wasm_opt" -Oz "$bound" -o "$bound.opt"
    mv "$bound.opt" "$bound"
    echo "web/build.sh: wasm-opt -Oz $bound_size -> $(du -b "$bound" | cut -f1) bytes in $(( $(date +%s) - start )) s"
else
    echo "web/build.sh: no wasm-opt at $wasm_opt (npm ci --prefix web installs it); the wasm stays at $bound_size bytes"
fi
cp web/index.html "$out/"
echo "web/build.sh: $(du -b "$bound" | cut -f1) bytes of wasm in $out/" \
     "(raw $(du -b "$wasm" | cut -f1)); serve with: python3 -m http.server --bind 127.0.0.1 --directory $out"
