#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Regenerates the committed PNG icons (hicolor/NxN/apps) from the SVG beside this script, so the
# build needs no SVG converter. Needs rsvg-convert (Debian: librsvg2-bin).
set -euo pipefail
cd "$(dirname "$0")"
id=io.github.trajfill.TrajFill
for n in 16 22 24 32 48 64 128 256; do
    mkdir -p "hicolor/${n}x${n}/apps"
    rsvg-convert --width "$n" --height "$n" --format png --output "hicolor/${n}x${n}/apps/$id.png" "$id.svg"
done
