#!/usr/bin/env bash
# Build the libFuzzer targets (the fuzz preset: clang, libFuzzer, ASan and UBSan; only trajfill_core and the
# fuzz targets are built) and run each one for TRAJFILL_FUZZ_SECONDS (default 60) seconds, two at a time,
# seeded from tests/data and ../shared/data (when it exists). A target that crashes, hangs or aborts on a
# check fails the script; its input is kept in build/fuzz/findings/<target>/ so it can be fixed, and, once
# fixed, committed under tests/data/fuzz-regressions/<target>/ (tests/fuzz/regressions_test.cpp replays those).
#   TRAJFILL_FUZZ_SECONDS=10 bash scripts/fuzz.sh     # a quicker local run
#   TRAJFILL_FUZZ_BUILD_JOBS=1 bash scripts/fuzz.sh   # build on one core (default 2)
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
secs="${TRAJFILL_FUZZ_SECONDS:-60}"
build_jobs="${TRAJFILL_FUZZ_BUILD_JOBS:-2}"

# clang with libFuzzer (the runtime is only recommended by clang's Debian package, so named here too).
probe="$(mktemp -d)"
trap 'rm -rf "$probe"' EXIT
echo 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }' >"$probe/p.cpp"
if ! clang++ -fsanitize=fuzzer,address,undefined "$probe/p.cpp" -o "$probe/p" >/dev/null 2>&1; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends clang libclang-rt-dev
fi

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake --preset fuzz "${launcher[@]}" >/dev/null
cmake --build build/fuzz -j "$build_jobs" --target fuzz_targets
built=$(date +%s)
echo "fuzz.sh: fuzz targets built in $((built - start)) s"

bin=build/fuzz/tests/fuzz
seeds=(tests/data)
[ -d ../shared/data ] && seeds+=(../shared/data)
targets=(fuzz_c3d fuzz_trc fuzz_mokka fuzz_nexus_csv fuzz_csv fuzz_qtm_tsv fuzz_motive_csv fuzz_fill fuzz_roundtrip)
work=build/fuzz/fuzz-run
rm -rf "$work"
mkdir -p "$work"

# An undefined-behaviour report is a finding too (UBSan would print it and go on).
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"

run_one() {
  local t="$1"
  mkdir -p "$work/$t/corpus" "$work/$t/artifacts"
  # New inputs go to the first (scratch) corpus folder; the seed folders are only read.
  if "$bin/$t" -max_total_time="$secs" -timeout=30 -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="$work/$t/artifacts/" "$work/$t/corpus" "${seeds[@]}" >"$work/$t/log" 2>&1; then
    echo "fuzz.sh: $t clean ($(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$work/$t/log" | grep -o '[0-9]*$') runs)"
  else
    echo "fuzz.sh: $t FAILED (log: $work/$t/log)"
    tail -n 40 "$work/$t/log"
    return 1
  fi
}

# Two targets at a time (the machine has two cores).
pids=()
failed=0
for t in "${targets[@]}"; do
  run_one "$t" &
  pids+=($!)
  if ((${#pids[@]} == 2)); then
    wait "${pids[0]}" || failed=1
    pids=("${pids[1]}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || failed=1; done

# Keep what crashed under build/fuzz/findings/<folder>/ (named like the readers' format ids, or fill /
# roundtrip), outside the source tree: tests/fuzz/regressions_test.cpp replays tests/data/fuzz-regressions/,
# and an input copied there before its fix would fail the next test pass of the same run.
for t in "${targets[@]}"; do
  folder="${t#fuzz_}"
  [ "$folder" = nexus_csv ] && folder=nexus-csv
  [ "$folder" = qtm_tsv ] && folder=qtm-tsv
  [ "$folder" = motive_csv ] && folder=motive-csv
  # crash-, timeout-, oom- and leak- files are findings; slow-unit- files only notes.
  for f in "$work/$t"/artifacts/{crash,timeout,oom,leak}-*; do
    [ -e "$f" ] || continue
    mkdir -p "build/fuzz/findings/$folder"
    cp "$f" "build/fuzz/findings/$folder/"
    echo "fuzz.sh: $t: input kept as build/fuzz/findings/$folder/$(basename "$f")"
  done
done
echo "fuzz.sh: done in $(($(date +%s) - start)) s (build $((built - start)) s)"
if ((failed)); then
  echo "fuzz.sh: a fuzz target failed; fix the code, then move its input from build/fuzz/findings/ to tests/data/fuzz-regressions/"
  exit 1
fi
