#!/usr/bin/env bash
# clang-tidy (.clang-tidy) over core/ and app/ with the CI build's compile database.
#   scripts/tidy.sh            every .cpp file of core/ and app/
#   scripts/tidy.sh FILE...    only these files
# Exits non-zero when clang-tidy reports anything (the config makes every warning an error).
# Not run by CI (a few minutes on 2 cores); run it before sending a change to core/ or app/.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-tidy >/dev/null || { echo "tidy.sh: clang-tidy is not installed (apt-get install clang-tidy)" >&2; exit 2; }
# Configure (not build) the ci preset so the database lists every source file, new ones too.
cmake --preset ci >/dev/null
db=build/ci/compile_commands.json
if (($#)); then
  files=("$@")
else
  mapfile -t files < <(python3 - "$db" <<'PY'
import json, os, sys
root = os.getcwd() + "/"
for e in json.load(open(sys.argv[1])):
    f = os.path.relpath(e["file"], root)
    if f.startswith(("core/", "app/")):
        print(f)
PY
)
fi
jobs="${TIDY_JOBS:-$(nproc)}"
# GCC-only warning flags in the database (-Wno-restrict) are unknown to clang.
printf '%s\0' "${files[@]}" | xargs -0 -n 1 -P "$jobs" \
  clang-tidy -p build/ci --quiet --extra-arg=-Wno-unknown-warning-option
echo "tidy.sh: ${#files[@]} files clean"
