#!/usr/bin/env bash
# Rewrites tests/golden/tiny.json from this build's tiny studies (tests/test_golden.cpp). Do it
# only when a change is meant to move the headline numbers, and say why in the commit.
# Usage: tests/golden/regenerate.sh [build-dir]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build}
cmake --build "$build" --target test_golden
SILODEM_REGENERATE_GOLDEN=1 "$build/tests/test_golden" --gtest_filter=Golden.*
git -C "$here" diff --stat -- tiny.json
