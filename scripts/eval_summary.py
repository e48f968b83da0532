#!/usr/bin/env python3
"""Summarise `trajfill-cli evaluate --csv` files: per file and gap length, the geometric mean over the
markers of each method's mean error, and ratios against a reference method.

usage: eval_summary.py [--auto auto] [--ref pca] [--multi pca,local-pca,rigid-body,kalman] FILE.csv...
"""
import argparse, collections, csv, math, sys

ap = argparse.ArgumentParser()
ap.add_argument('files', nargs='+')
ap.add_argument('--auto', default='auto')
ap.add_argument('--ref', default='pca')
ap.add_argument('--multi', default='pca,local-pca,rigid-body,kalman,pattern')
ap.add_argument('--min-length', type=int, default=20)
ap.add_argument('--markdown', action='store_true', help='also print the per-trial rows as a Markdown table')
a = ap.parse_args()
multi = set(a.multi.split(','))

def gmean(v):
    v = [max(x, 1e-6) for x in v]
    return math.exp(sum(math.log(x) for x in v) / len(v)) if v else float('nan')

pooled = collections.defaultdict(list)   # method -> errors of every row with length >= min
mm3 = collections.Counter(); rows50 = collections.Counter()
worst = []
md = []
for path in a.files:
    rows = list(csv.DictReader(open(path)))
    by = collections.defaultdict(lambda: collections.defaultdict(dict))  # length -> marker -> method -> mean
    fails = collections.Counter()
    for r in rows:
        L = int(r['gap_frames'])
        if int(r['failures']) > 0:
            fails[(L, r['method'])] += int(r['failures'])
        if int(r['gaps']) - int(r['failures']) <= 0:
            continue
        by[L][r['marker']][r['method']] = float(r['mean_mm'])
    print(f'== {path}')
    for L in sorted(by):
        methods = sorted({m for mk in by[L].values() for m in mk})
        # markers where every method has a value
        markers = [mk for mk, d in by[L].items() if all(m in d for m in methods)]
        g = {m: gmean([by[L][mk][m] for mk in markers]) for m in methods}
        fixed = [m for m in methods if m != a.auto]
        best = min(fixed, key=lambda m: g[m]) if fixed else None
        line = f'  L={L:4d} markers={len(markers):3d} best={best} {g.get(best, float("nan")):.2f} mm'
        if a.auto in g and best:
            ratio = g[a.auto] / g[best]
            line += f'  auto={g[a.auto]:.2f} auto/best={ratio:.3f}'
            if L >= a.min_length:
                worst.append((ratio, path, L))
        if a.auto in g and a.ref in g:
            line += f'  auto/{a.ref}={g[a.auto] / g[a.ref]:.3f}'
        if a.auto in g and best:
            md.append(f"| {path.split('/')[-1].rsplit('.', 1)[0]} | {L} | {len(markers)} | {best} {g[best]:.2f} | {g.get(a.ref, float('nan')):.2f} | {g[a.auto]:.2f} | {g[a.auto] / g[best]:.2f} |")
        failtxt = ', '.join(f'{m}:{n}' for (l, m), n in fails.items() if l == L)
        if failtxt:
            line += f'  refusals[{failtxt}]'
        print(line)
        if L >= a.min_length:
            for mk in markers:
                for m in methods:
                    pooled[m].append(by[L][mk][m])
        if L == 50:
            for mk in markers:
                ms = [by[L][mk][m] for m in methods if m in multi]
                if ms:
                    rows50[path] += 1
                    mm3[path] += min(ms) <= 3.0
print('== pooled over every row of', a.min_length, '+ frames (mean of row means)')
for m, v in sorted(pooled.items(), key=lambda kv: sum(kv[1]) / len(kv[1])):
    print(f'  {m:40s} {sum(v) / len(v):7.3f} mm  (gmean {gmean(v):.3f})')
if a.auto in pooled and a.ref in pooled:
    print(f'  auto / {a.ref} pooled: {sum(pooled[a.auto]) / sum(pooled[a.ref]):.3f}')
if rows50:
    tot = sum(rows50.values()); ok = sum(mm3.values())
    print(f'== 50-frame rows with best multi-marker method <= 3 mm: {ok}/{tot} = {100.0 * ok / tot:.0f}%')
if worst:
    worst.sort(reverse=True)
    print('== worst auto/best rows (>= min length):', ', '.join(f'{r:.3f} {p.split("/")[-1]} L={L}' for r, p, L in worst[:5]))
if a.markdown and md:
    print()
    print('| trial | gap (frames) | markers | best fixed method (mm) | pca (mm) | auto (mm) | auto / best |')
    print('|---|---|---|---|---|---|---|')
    print('\n'.join(md))
