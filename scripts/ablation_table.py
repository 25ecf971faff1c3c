#!/usr/bin/env python3
# The ablation table of scripts/ablate_new_people.sh (docs/accuracy.md, "New people"), as Markdown, from
# WORKDIR/runs/NAME/{test_mm,test_tr,test_007,val,val_bandai}.json (eval results); the whole test set is
# combined from the three actors (frame-weighted per combination, as eval aggregates: for the shipped default
# it equals the one eval of all three in its metadata to 1e-6 cm). Python's standard library only.
# Usage: python3 scripts/ablation_table.py WORKDIR [NAME ...]
import json, os, sys
LOCS = ['lw', 'rw', 'lp', 'rp', 'h']
def load(n, f):
    p = os.path.join(WORK, 'runs', n, f + '.json')
    return json.load(open(p)) if os.path.exists(p) else None
def combine(parts):
    combos = {}
    for c in parts[0]['combinations']:
        fr = [p['combinations'][c]['frames'] for p in parts]
        tot = sum(fr)
        e = {'frames': tot, 'mpjve_cm': sum(f * p['combinations'][c]['mpjve_cm'] for f, p in zip(fr, parts)) / tot,
             'bone_rotation_deg': {}}
        for l in LOCS:
            v = [p['combinations'][c]['bone_rotation_deg'].get(l) for p in parts]
            if v[0] is not None:
                e['bone_rotation_deg'][l] = sum(f * x for f, x in zip(fr, v)) / tot
        combos[c] = e
    return combos
def summary(combos):
    dev = {}
    for k in (1, 2, 3):
        cs = [c for c in combos if len(c.split('_')) == k]
        dev[k] = sum(combos[c]['mpjve_cm'] for c in cs) / len(cs)
    bones = {}
    for l in LOCS:
        cs = [c for c in combos if l in c.split('_')]
        bones[l] = sum(combos[c]['bone_rotation_deg'][l] for c in cs) / len(cs)
    return dev, bones
if __name__ == '__main__':
    if len(sys.argv) < 2: sys.exit('usage: ablation_table.py WORKDIR [NAME ...]')
    WORK = sys.argv[1]
    runs = sys.argv[2:] or ['default', 'control', 'placement', 'offsets', 'tempo', 'bodies', 'all', 'all_offsets']
    print('| run | test 1/2/3-device MPJVE cm | 1→3 gain cm (%) | device bones ° lw / rw / lp / rp / h | HDM05 mm | HDM05 tr | CMU 7 | validation: CMU 6 | Bandai-Namco 001 |')
    print('|---|---|---|---|---|---|---|---|---|')
    for n in runs:
        parts = [load(n, f'test_{a}') for a in ('mm', 'tr', '007')]
        if any(p is None for p in parts): continue
        d, b = summary(combine(parts))
        g = d[1] - d[3]
        cells = []
        for p in parts + [load(n, 'val'), load(n, 'val_bandai')]:
            cells.append(' / '.join(f'{x:.1f}' for x in summary(p['combinations'])[0].values()) if p else '–')
        print(f"| {n} | {d[1]:.2f} / {d[2]:.2f} / {d[3]:.2f} | {g:.2f} ({100 * g / d[1]:.0f} %) | "
              + ' / '.join(f'{b[l]:.0f}' for l in LOCS) + ' | ' + ' | '.join(cells) + ' |')
