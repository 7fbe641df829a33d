#!/usr/bin/env bash
# Every test: the Rust workspace's, then the Python package's (built from python/ and installed
# into a virtual environment of its own, target/python-venv, with its test dependencies).
#   QUADSIM_TEST_RAY=0 bash tests/run.sh   skips installing Ray and its sweep test.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== Rust: cargo test --workspace ($(date +%T))"
# The Python extension module is a cdylib built by maturin below, not a test target.
cargo test --workspace --exclude quadsim-python
# The Python tests compare with the command-line tool: the binary the integration tests built
# (a separate `cargo build` would resolve the dependencies' features without the dev-dependencies
# and rebuild them).
bin=target/debug/quadsim
[ -x "$bin" ] || { echo "cargo test left no $bin" >&2; exit 1; }

echo "== Python: the package in target/python-venv, pytest python/tests ($(date +%T))"
venv=target/python-venv
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
py="$venv/bin/python"
"$py" -m pip install --quiet --upgrade pip
# mcap + mcap-protobuf-support and websockets: the third-party readers of the logs and the live view;
# moviepy: gymnasium's RecordVideo writes the rendered frames with it.
deps=(numpy gymnasium pytest mcap mcap-protobuf-support websockets moviepy)
if [ "${QUADSIM_TEST_RAY:-1}" != "0" ]; then
  deps+=(ray)
fi
"$py" -m pip install --quiet "${deps[@]}"
# The test build's profile, whose dependencies cargo test has just built (a plain
# `pip install ./python` builds the optimised release wheel instead).
echo "-- the wheel ($(date +%T))"
MATURIN_PEP517_ARGS="--profile dev" "$py" -m pip install --quiet --no-deps --force-reinstall ./python
echo "-- pytest ($(date +%T))"
QUADSIM_BIN="$bin" "$py" -m pytest -q python/tests
