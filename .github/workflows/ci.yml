# CI: exactly the README's test command (.ci/run = `cargo xtask test`), on Debian, where
# `cargo xtask test` installs the rest itself: rustfmt, clippy, the wasm32 and thumbv7em
# targets, wasm-bindgen-cli (the lock file's version), Trunk, wasm-pack, npm's binaryen and
# Debian's chromium and chromium-driver.
name: CI

on:
  push:
  pull_request:
  workflow_dispatch:

permissions:
  contents: read

concurrency:
  group: ci-${{ github.ref }}
  cancel-in-progress: true

jobs:
  test:
    runs-on: ubuntu-latest
    timeout-minutes: 90
    container:
      # Debian, so that `apt-get install chromium` is a real browser (Ubuntu's is a snap).
      # The Rust this workspace is verified with; a newer clippy may add lints (-D warnings).
      image: rust:1.95-bookworm
      # Chromium needs more shared memory than Docker's 64 MB default.
      options: --shm-size=2g
    steps:
      - uses: actions/checkout@v4

      # The cargo-installed tools (Trunk, wasm-bindgen-cli, wasm-pack: ~14 min to build; mdBook ~8)
      # and the registry. xtask reinstalls a tool whose version does not match.
      - uses: actions/cache@v4
        with:
          path: |
            /usr/local/cargo/bin/trunk
            /usr/local/cargo/bin/wasm-bindgen
            /usr/local/cargo/bin/wasm-bindgen-test-runner
            /usr/local/cargo/bin/wasm2es6js
            /usr/local/cargo/bin/wasm-pack
            /usr/local/cargo/bin/mdbook
            /usr/local/cargo/registry/index
            /usr/local/cargo/registry/cache
          key: cargo-tools-${{ hashFiles('Cargo.lock', 'xtask/src/tools.rs') }}
          restore-keys: cargo-tools-

      - name: cargo xtask test
        run: bash .ci/run
        env:
          CI: "true"
          CARGO_TERM_COLOR: always

      # The screenshots of the served dist/ page (WebGL2 and WebGPU), also when a step failed.
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: screenshots
          path: artifacts/
          if-no-files-found: warn
