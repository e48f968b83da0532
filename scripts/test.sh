#!/usr/bin/env bash
# Install, build (warnings are errors) and run every test; then build and run them again under
# AddressSanitizer and UndefinedBehaviorSanitizer (the dev-asan preset, benchmarks not built).
# TRAJFILL_SKIP_ASAN=1 skips the sanitizer pass (a quick local check; CI always runs it).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
export QT_QPA_PLATFORM=offscreen
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"; chmod 700 "$XDG_RUNTIME_DIR"
bash scripts/check_format.sh
cmake --preset ci
cmake --build --preset ci
ctest --preset ci
# The Debian package from build/ci: cpack -G DEB, its Depends and file list, and the unpacked trajfill-cli run on its sample.
bash scripts/package.sh
# Every libFuzzer target for 60 s (scripts/fuzz.sh: the fuzz preset, clang); TRAJFILL_SKIP_FUZZ=1 skips it.
if [ "${TRAJFILL_SKIP_FUZZ:-0}" = 1 ]; then
  echo "test.sh: fuzz step skipped (TRAJFILL_SKIP_FUZZ=1)"
else
  bash scripts/fuzz.sh
fi
if [ "${TRAJFILL_SKIP_ASAN:-0}" = 1 ]; then
  echo "test.sh: ASan/UBSan pass skipped (TRAJFILL_SKIP_ASAN=1)"
  exit 0
fi
# Any report fails the test that made it: the first ASan or UBSan error ends the process with
# a non-zero status. Leaks (LeakSanitizer) are checked at exit for every test but the editor's:
# Qt's offscreen platform and fontconfig keep caches to the end of the process, which LSan
# reports as leaks; tests/lsan.supp holds suppressions for system libraries should any be needed.
asan="halt_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0"
cmake --preset dev-asan
cmake --build --preset dev-asan
ASAN_OPTIONS="$asan:detect_leaks=1" ctest --preset dev-asan -E '^ui[.]'
ASAN_OPTIONS="$asan:detect_leaks=0" ctest --preset dev-asan -R '^ui[.]'
