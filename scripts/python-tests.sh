#!/usr/bin/env bash
# The Python package: builds and installs the abi3 wheel of crates/nsel-py into .venv (created if
# missing), then runs its pytest suite, checks the hand-written stubs with mypy --strict (through
# crates/nsel-py/tests/typing_usage.py) and against the compiled module with mypy's stubtest.
# Called by scripts/test.sh; works on a fresh machine with python3 (>= 3.10), cargo and PyPI.
set -euo pipefail
cd "$(dirname "$0")/.."
export PIP_DISABLE_PIP_VERSION_CHECK=1

if [ ! -x .venv/bin/python ]; then
    echo "== python3 -m venv .venv"
    python3 -m venv .venv
fi
PY=.venv/bin/python

echo "== pip install maturin numpy pytest mypy matplotlib dask[distributed]"
"$PY" -m pip install -q maturin numpy pytest mypy matplotlib "dask[distributed]"

echo "== pip install ./crates/nsel-py (maturin, release build)"
"$PY" -m pip install ./crates/nsel-py

echo "== pytest crates/nsel-py/tests"
"$PY" -m pytest crates/nsel-py/tests -q

echo "== mypy --strict crates/nsel-py/tests/typing_usage.py"
"$PY" -m mypy --strict crates/nsel-py/tests/typing_usage.py

echo "== stubtest nsel._nsel (the stubs match the compiled module)"
"$PY" -m mypy.stubtest nsel._nsel
