# GitHub Pages: `cargo xtask build` writes a release dist/ with relative paths (it works from
# the repository's sub-path, https://<owner>.github.io/<repo>/), and `cargo xtask docs` the
# book (mdBook, relative links too); the lab is deployed at the root, the book under book/.
# Settings > Pages > Source must be "GitHub Actions".
name: Pages

on:
  push:
    branches: [main]
  workflow_dispatch:

permissions:
  contents: read
  pages: write
  id-token: write

# One deployment at a time; a queued one is not cancelled, so the newest push wins.
concurrency:
  group: pages
  cancel-in-progress: false

jobs:
  build:
    runs-on: ubuntu-latest
    timeout-minutes: 60
    steps:
      - uses: actions/checkout@v4

      # Trunk and wasm-bindgen-cli take ~11 min to build, mdBook ~8; xtask reinstalls a tool
      # whose version does not match.
      - uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/bin/trunk
            ~/.cargo/bin/wasm-bindgen
            ~/.cargo/bin/wasm-bindgen-test-runner
            ~/.cargo/bin/wasm2es6js
            ~/.cargo/bin/mdbook
            ~/.cargo/registry/index
            ~/.cargo/registry/cache
          key: pages-tools-${{ hashFiles('Cargo.lock', 'xtask/src/tools.rs') }}
          restore-keys: pages-tools-

      - name: cargo xtask build
        # Installs the wasm32 target, wasm-bindgen-cli (the lock file's version), Trunk
        # 0.21.14 and npm's binaryen (wasm-opt) when missing, then `trunk build --release`.
        run: cargo xtask build

      - name: cargo xtask docs
        # Installs mdBook at the pinned version when missing, builds the book into
        # target/book/ and fails on a broken link; the book goes beside the lab.
        run: |
          cargo xtask docs
          rm -rf dist/book
          cp -r target/book dist/book

      - uses: actions/configure-pages@v5

      - uses: actions/upload-pages-artifact@v4
        with:
          path: dist

  deploy:
    needs: build
    runs-on: ubuntu-latest
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - id: deployment
        uses: actions/deploy-pages@v4
