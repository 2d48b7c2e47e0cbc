#!/usr/bin/env python3
"""ES-FEM experiment: summary of the per-analysis CSV written by EsfemExperiment.DISABLED_CrushedBox (ESFEM_CSV).
   python3 tests/protocols/esfem_paired_summary.py paired.csv"""
import collections
import csv
import statistics
import sys

MODELS = ['cst', 'es', 'es_mean', 'es_area', 'cst_mean']
rows = list(csv.DictReader(open(sys.argv[1])))
by = collections.defaultdict(dict)
for r in rows:
    by[(int(r['step']), int(r['id']))][r['model']] = r
pairs = [d for d in by.values() if all(m in d for m in MODELS) and d['cst']['elements'] != '0']
print(f'{len(pairs)} paired analyses (same body, same loads, every model)')

first_meet = {m: {} for m in MODELS}
first_ok = {m: {} for m in MODELS}
for (st, i), d in sorted(by.items()):
    for m in MODELS:
        if m not in d:
            continue
        if d[m]['breaks'] == '1':
            first_meet[m].setdefault(i, st)
        if d[m]['verdict'] == '1':
            first_ok[m].setdefault(i, st)
print('| model | particles meeting Rat_F | of them with a valid split | median size of those, mm |'
      ' first step meeting Rat_F vs cst (median, particles met by both) |')
for m in MODELS:
    sizes = [float(by[(st, i)][m]['size']) * 1e3 for i, st in first_ok[m].items()]
    both = [first_meet[m][i] - first_meet['cst'][i] for i in first_meet[m] if i in first_meet['cst']]
    print(f"| {m} | {len(first_meet[m])} | {len(first_ok[m])} | "
          f"{statistics.median(sizes) if sizes else float('nan'):.2f} | "
          f"{statistics.median(both) if both else float('nan'):+.0f} steps ({len(both)}) |")

# Loaded pairs: any model with Rat >= 0.2.
hot = [d for d in pairs if max(float(d[m]['rat']) for m in MODELS) >= 0.2]
print(f'\n{len(hot)} paired analyses with Rat >= 0.2 in some model')
print('| model | mean Rat | Rat - cst: mean | median | 10 % | 90 % | plastic within 0.15 size of a contact (breaking) |'
      ' mean plastic distance / size (breaking) |')
for m in MODELS:
    rat = [float(d[m]['rat']) for d in hot]
    diff = sorted(float(d[m]['rat']) - float(d['cst']['rat']) for d in hot)
    brk = [d[m] for d in hot if d[m]['breaks'] == '1']
    near = statistics.mean(float(r['plastic_near_frac']) for r in brk) if brk else float('nan')
    dist = statistics.mean(float(r['plastic_dist_rel']) for r in brk) if brk else float('nan')
    q = lambda p: diff[int(p * (len(diff) - 1))]
    print(f'| {m} | {statistics.mean(rat):.3f} | {statistics.mean(diff):+.4f} | {q(0.5):+.4f} | {q(0.1):+.4f} |'
          f' {q(0.9):+.4f} | {near:.3f} | {dist:.3f} |')

# Both meet Rat_F: the cut.
print('\nwhen cst and the model both meet Rat_F on the same analysis:')
print('| model | analyses | smaller fragment Feret / size: cst | model | same veto verdict |')
for m in MODELS[1:]:
    both = [d for d in pairs if d['cst']['breaks'] == '1' and d[m]['breaks'] == '1']
    fc = [float(d['cst']['frag_feret_rel']) for d in both if float(d['cst']['frag_feret_rel']) >= 0]
    fm = [float(d[m]['frag_feret_rel']) for d in both if float(d[m]['frag_feret_rel']) >= 0]
    same = sum(d['cst']['verdict'] == d[m]['verdict'] for d in both)
    print(f'| {m} | {len(both)} | {statistics.mean(fc) if fc else float("nan"):.3f} |'
          f' {statistics.mean(fm) if fm else float("nan"):.3f} | {same} |')

# Size veto: fragments of particles that cannot be split into two >= 0.5 mm pieces at all.
print('\nsize-vetoed analyses by parent size (min Feret), all models pooled:')
v = [float(d[m]['size']) * 1e3 for d in pairs for m in MODELS if d[m]['verdict'] == '2']
for lo, hi in [(0, 1.0), (1.0, 1.5), (1.5, 2.0), (2.0, 9)]:
    print(f'  {lo}-{hi} mm: {sum(lo <= s < hi for s in v)}')
