#!/usr/bin/env bash
# Install, build and open the editor on the bundled sample trial.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake --preset release
cmake --build --preset release
exec ./build/release/app/trajfill "${@:-resources/samples/walkingOptiTrack.c3d}"
