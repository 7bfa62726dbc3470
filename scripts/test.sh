#!/usr/bin/env bash
# Sets everything up, builds, and runs every test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
# MCDT_TEST_DEPS: also install what only the tests use (chromium, for the report's browser test).
MCDT_TEST_DEPS=1 bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 900
