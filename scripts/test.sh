#!/usr/bin/env bash
# Runs every check and test of nsel: the README's test command, and what .ci/run calls.
# On a fresh machine it sets up what it needs (rustfmt, clippy, a Python venv in .venv).
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== toolchain"
rustup component add rustfmt clippy >/dev/null 2>&1 || true

echo "== cargo fmt --check"
cargo fmt --all --check

echo "== cargo clippy -D warnings"
cargo clippy --workspace --all-targets -- -D warnings

echo "== no_std build of nsel-core"
cargo check -p nsel-core --no-default-features --features libm

echo "== cargo doc -D warnings (the docs are the API of the crates)"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --workspace --quiet

echo "== cargo test"
cargo test --workspace

echo "== Python wheel and tests"
bash scripts/python-tests.sh
