#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""How many real gaps the suspect-gap check flags (docs/fill-methods.md, "Suspect gaps").

Runs `trajfill-cli gaps FILE --json` on every trial under the given folders and counts the interior
gaps (both edges inside the trial) and those marked suspect, separately for labelled markers and for
unlabelled trajectories (labels starting '*', 'Unlabel' or 'C_' after any subject prefix), which hold
fragments of several markers and so are discontinuous by construction.

    scripts/suspect_rate.py build/dev/app/trajfill-cli tests/data resources/samples ../shared/data
"""
import json
import pathlib
import subprocess
import sys

EXTS = {".c3d", ".trc", ".csv", ".txt"}


def unlabelled(label):
    bare = label.rsplit(":", 1)[-1]
    return bare.startswith("*") or bare.lower().startswith("unlabel") or bare.startswith("C_")


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    cli, roots = sys.argv[1], sys.argv[2:]
    files = sorted(p for r in roots for p in pathlib.Path(r).rglob("*")
                   if p.is_file() and p.suffix.lower() in EXTS and "fuzz" not in p.parts)
    read = 0
    count = {False: [0, 0], True: [0, 0]}  # unlabelled? -> [interior, suspect]
    listed = []
    for f in files:
        r = subprocess.run([cli, "gaps", str(f), "--json"], capture_output=True, text=True)
        if r.returncode != 0:
            continue
        read += 1
        for g in json.loads(r.stdout)["gaps"]:
            if g["at_start"] or g["at_end"]:
                continue
            u = unlabelled(g["marker"])
            count[u][0] += 1
            if g.get("suspect"):
                count[u][1] += 1
                if not u:
                    listed.append(f"  {f} {g['marker']} {g['first']}-{g['last']}: {g['suspect_reason']}")
    print("\n".join(listed))
    for u, name in ((False, "labelled markers"), (True, "unlabelled trajectories")):
        n, s = count[u]
        print(f"{name}: {s} of {n} interior gaps suspect ({100.0 * s / n if n else 0:.2f}%)")
    print(f"{read} of {len(files)} files read")


if __name__ == "__main__":
    main()
