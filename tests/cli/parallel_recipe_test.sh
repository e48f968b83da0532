#!/usr/bin/env bash
# The README's GNU parallel recipe, run as written on a folder of real trials (tests/data/c3d: walks, Vicon
# and Motion Analysis samples, damaged and empty files): every file gets a report, the merged report lists them all,
# and running the recipe again with --resume does nothing new.
#   parallel_recipe_test.sh README.md DIR_OF_trajfill-cli TRIALS_DIR
set -euo pipefail
readme="$1"; bindir="$(cd "$2" && pwd)"; trials="$(cd "$3" && pwd)"
if ! command -v parallel >/dev/null; then
  echo "GNU parallel is not installed (scripts/deps.sh installs it)"; exit 77
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export PATH="$bindir:$PATH"
export HOME="$work/home"; mkdir -p "$HOME/.parallel"; touch "$HOME/.parallel/will-cite"
# The recipe: the shell block after the "gnu-parallel recipe" marker, without its first line (which sets the
# study and output folders; set here instead).
recipe="$(awk '/<!-- gnu-parallel recipe -->/{f=1; next} f && /^```bash/{b=1; next} b && /^```/{exit} b' "$readme" | tail -n +2)"
[ -n "$recipe" ] || { echo "no gnu-parallel recipe in $readme"; exit 1; }
echo "recipe:"; echo "$recipe"
study="$work/study"; out="$work/filled"
mkdir -p "$study"; cp "$trials"/*.c3d "$study"/
n=$(ls "$study"/*.c3d | wc -l)

run() { (cd "$work" && study="$study" out="$out" bash -c "set +e; $recipe" >"$work/log" 2>&1) || true; cat "$work/log"; }
run
reports=$(ls "$out"/*.report.json | wc -l)
[ "$reports" -eq "$n" ] || { echo "expected $n reports, found $reports"; exit 1; }
[ -f "$out/report.json" ] && [ -f "$out/report.csv" ] && [ -f "$out/report.html" ] || { echo "no merged report"; exit 1; }
python3 - "$out/report.json" "$study" "$n" <<'PY'
import json, os, sys
files = json.load(open(sys.argv[1]))["files"]
n = int(sys.argv[3])
inputs = {f["input"] for f in files}
want = {os.path.join(sys.argv[2], f) for f in os.listdir(sys.argv[2])}
assert inputs == want, (sorted(inputs ^ want))
bad = [f for f in files if f["outcome"] in ("unreadable", "failed")]
good = [f for f in files if f["outcome"] not in ("unreadable", "failed")]
assert any(f["input"].endswith("empty.c3d") for f in bad), "the empty file is reported unreadable"
assert all(f["reason"] for f in bad), "every failure says why"
assert len(good) >= n // 2, "most real trials are filled"
assert all(os.path.exists(f["output"]) for f in good), "every filled trial was written"
print(f"merged report: {len(files)} files, {len(bad)} unreadable")
PY
jobs=$(tail -n +2 "$out/joblog" | wc -l)
[ "$jobs" -eq "$n" ] || { echo "joblog has $jobs jobs, expected $n"; exit 1; }
before=$(stat -c %Y "$out"/*-filled.c3d | sort | md5sum)
sleep 1
run
jobs=$(tail -n +2 "$out/joblog" | wc -l)
[ "$jobs" -eq "$n" ] || { echo "--resume ran jobs again: joblog has $jobs"; exit 1; }
after=$(stat -c %Y "$out"/*-filled.c3d | sort | md5sum)
[ "$before" = "$after" ] || { echo "--resume rewrote outputs"; exit 1; }
echo "the recipe filled $n files and --resume ran none again"
