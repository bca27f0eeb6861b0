#!/usr/bin/env bash
# Runs exactly what CI runs: formatting, lints with warnings denied, docs, tests.
# Usage: bash scripts/check.sh   (from anywhere inside the repository)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
export RUSTDOCFLAGS="${RUSTDOCFLAGS:--D warnings}"
echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy (release profile, all targets, -D warnings)"
cargo clippy --release --workspace --all-targets -- -D warnings
echo "== cargo doc"
cargo doc --release --workspace --no-deps --quiet
echo "== cargo test (release profile)"
cargo test --release --workspace
