#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Builds the Debian package from an already configured build (default build/ci, as scripts/test.sh leaves it;
# TRAJFILL_BUILD_DIR=... for another) and checks it: the control fields (Depends from dpkg-shlibdeps), the file
# list, then unpacks it into an empty root and runs that root's trajfill-cli on that root's sample trial.
# Exits non-zero on the first failure. Install the result with: sudo apt install ./build/ci/trajfill_*.deb
set -euo pipefail
cd "$(dirname "$0")/.."
build="${TRAJFILL_BUILD_DIR:-build/ci}"
fail() { echo "package.sh: $*" >&2; exit 1; }
[ -f "$build/CPackConfig.cmake" ] || fail "$build is not a configured build (run: cmake --preset ci)"
for tool in cpack dpkg-deb dpkg-shlibdeps desktop-file-validate; do
    command -v "$tool" >/dev/null || fail "$tool not found (scripts/deps.sh installs it)"
done
start=$(date +%s.%N)

# Up to date programs (nothing to do after scripts/test.sh's build), then the package.
has_ui=$(sed -n 's/^TRAJFILL_BUILD_UI:BOOL=//p' "$build/CMakeCache.txt")
targets=(trajfill-cli); [ "$has_ui" = ON ] && targets+=(trajfill)
cmake --build "$build" --target "${targets[@]}" >/dev/null
built=$(date +%s.%N)
version=$(sed -n 's/^set(CPACK_PACKAGE_VERSION "\(.*\)")$/\1/p' "$build/CPackConfig.cmake")
arch=$(dpkg --print-architecture)
deb="$build/trajfill_${version}_${arch}.deb"
rm -f "$deb"
cpack --config "$build/CPackConfig.cmake" -G DEB >"$build/cpack.log" 2>&1 || { cat "$build/cpack.log" >&2; fail "cpack failed"; }
[ -f "$deb" ] || fail "cpack made no $deb (see $build/cpack.log)"
packed=$(date +%s.%N)

# Control fields.
info=$(dpkg-deb -I "$deb")
field() { printf '%s\n' "$info" | sed -n "s/^ $1: //p"; }
[ "$(field Package)" = trajfill ] || fail "Package is '$(field Package)', not trajfill"
[ "$(field Version)" = "$version" ] || fail "Version is '$(field Version)', not $version"
[ "$(field Architecture)" = "$arch" ] || fail "Architecture is '$(field Architecture)'"
[ "$(field Section)" = science ] || fail "Section is '$(field Section)', not science"
[ -n "$(field Maintainer)" ] || fail "no Maintainer"
[ -n "$(field Homepage)" ] || fail "no Homepage"
depends=$(field Depends)
for dep in libc6 libstdc++6; do
    [[ ",$depends," == *", $dep "* || ",$depends," == *",$dep "* ]] || fail "Depends lacks $dep: $depends"
done
if [ "$has_ui" = ON ]; then
    for dep in libqt6widgets6 libqcustomplot; do
        [[ "$depends" == *"$dep"* ]] || fail "Depends lacks $dep: $depends"
    done
fi

# File list.
files=$(dpkg-deb -c "$deb" | awk '{print $NF}')
want=(./usr/bin/trajfill-cli ./usr/share/man/man1/trajfill-cli.1 ./usr/share/mime/packages/trajfill.xml
      ./usr/share/trajfill/LICENSE ./usr/share/doc/trajfill/copyright ./usr/share/trajfill/samples/PROVENANCE.md)
for f in resources/samples/*; do want+=("./usr/share/trajfill/samples/$(basename "$f")"); done
if [ "$has_ui" = ON ]; then
    id=io.github.trajfill.TrajFill
    want+=(./usr/bin/trajfill ./usr/share/man/man1/trajfill.1 "./usr/share/applications/$id.desktop"
           "./usr/share/icons/hicolor/scalable/apps/$id.svg")
    for n in 16 22 24 32 48 64 128 256; do want+=("./usr/share/icons/hicolor/${n}x${n}/apps/$id.png"); done
fi
for f in "${want[@]}"; do
    grep -qxF "$f" <<<"$files" || fail "$deb lacks $f"
done

# Unpacked into an empty root: the programs run from there and find their own sample trials.
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
dpkg-deb -x "$deb" "$root"
cli="$root/usr/bin/trajfill-cli"
if ldd "$cli" | grep -q 'not found'; then ldd "$cli" >&2; fail "trajfill-cli needs libraries that are not installed"; fi
got=$("$cli" --version) || fail "trajfill-cli --version failed"
[[ "$got" == "$version"* ]] || fail "trajfill-cli --version says '$got', not $version"
sample="$root/usr/share/trajfill/samples/walkingOptiTrack.c3d"
out=$("$cli" info "$sample") || fail "trajfill-cli info $sample failed"
grep -q '3361' <<<"$out" || fail "trajfill-cli info does not report the sample's 3361 frames: $out"
json=$("$cli" info --json "$sample") || fail "trajfill-cli info --json failed"
grep -Eq '"frames": ?3361[,}]' <<<"$json" || fail "trajfill-cli info --json: no \"frames\": 3361: $json"
if [ "$has_ui" = ON ]; then
    ed="$root/usr/bin/trajfill"
    if ldd "$ed" | grep -q 'not found'; then ldd "$ed" >&2; fail "trajfill needs libraries that are not installed"; fi
    QT_QPA_PLATFORM=offscreen "$ed" --help >/dev/null || fail "trajfill --help failed"
    desktop-file-validate "$root/usr/share/applications/$id.desktop" || fail "desktop-file-validate failed"
fi
end=$(date +%s.%N)
secs() { awk -v s="$1" -v e="$2" 'BEGIN { printf "%.1f", e - s }'; }
size=$(du -k "$deb" | cut -f1)
echo "package.sh: $deb ($size KiB) checked in $(secs "$start" "$end") s" \
     "(build $(secs "$start" "$built") s, cpack $(secs "$built" "$packed") s, checks $(secs "$packed" "$end") s)"
echo "  Depends: $depends"
