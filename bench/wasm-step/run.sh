#!/bin/sh
# bench/wasm-step/run.sh [RUN] [ROUNDS]: builds the lab step for wasm32 as the page's wasm is
# built (profile wasm-release, then wasm-opt -Oz with web/index.html's features) and natively,
# then times both ROUNDS times, alternating (default run 0, 3 rounds). Noise on a shared machine
# is large: compare the best batches, and medians over rounds. Builds into the root's target/.
set -e
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
target="$root/target/wasm-step"
run=${1:-0}
rounds=${2:-3}
cd "$here"
# The root's lock pins the versions (cargo trims the copy to this crate's dependencies).
cp "$root/Cargo.lock" "$here/Cargo.lock"
cargo build --quiet --release --target-dir "$target"
cargo build --quiet --lib --profile wasm-release --target wasm32-unknown-unknown --target-dir "$target"
wasm_opt="$root/target/tools/binaryen/node_modules/.bin/wasm-opt"
[ -x "$wasm_opt" ] || wasm_opt=wasm-opt
wasm="$target/wasm-step.wasm"
"$wasm_opt" -Oz --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
  --enable-mutable-globals --enable-reference-types --enable-multivalue \
  "$target/wasm32-unknown-unknown/wasm-release/wasm_step.wasm" -o "$wasm"
i=0
while [ "$i" -lt "$rounds" ]; do
  "$target/release/wasm-step" "$run"
  node --no-liftoff "$here/run.mjs" "$wasm" "$run"
  i=$((i + 1))
done
