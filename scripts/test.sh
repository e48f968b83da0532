#!/usr/bin/env bash
# Install, build (warnings are errors) and run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
export QT_QPA_PLATFORM=offscreen
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"; chmod 700 "$XDG_RUNTIME_DIR"
bash scripts/check_format.sh
cmake --preset ci
cmake --build --preset ci
ctest --preset ci
