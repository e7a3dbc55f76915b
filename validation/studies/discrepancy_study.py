#!/usr/bin/env python3
"""The discrepancy workflow over many seeds (the larger study): for each design in
validation/designs, synthesize a data set per seed, analyse it with `pendular discrepancy --json`
and tabulate the decisions, how often the hidden effect is named, the confusions, and the gaps.

    python3 validation/studies/discrepancy_study.py --pendular build/app/pendular \
        --seeds 101:110 [--designs clean,capillary,...] [--jobs 2] [--strength-scale 1] [--out study.json]

--strength-scale F multiplies every hidden effect's strength in the designs (the [truth.effects]
values, and model.effects.ID=V in a series' set list) by F: the workflow at strengths the tests
do not use.

Each design's rate (the hidden effect named; for clean data and effects outside the catalogue,
any name at all) comes with its exact (Clopper-Pearson) 95 % interval.

Each run's row records its point count and the analysis' own wall time (wall_s; one core per
job, so --jobs up to the core count leaves it a one-core time); each design reports the median and
the largest.

Seeds start at 101 so the study does not reuse the tests' (11-13, 1-20 for clean).
"""
import argparse
import collections
import concurrent.futures
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
DESIGNS = os.path.join(HERE, '..', 'designs')
# design -> (hidden effect or None, baseline, extra options)
CASES = {
    'clean': (None, 'glass-transition', []),
    # clean, a third of the points within +-15 % of St_c: no false alarm from the bend of e(v0)
    'clean-near-stc': (None, 'glass-transition', []),
    # the same at P_gt = 5 and 50 MPa with e measured apart from v0 (its error independent of v0's)
    'clean-near-stc-independent-5mpa': (None, 'glass-transition', []),
    'clean-near-stc-independent-50mpa': (None, 'glass-transition', []),
    'roughness': ('roughness', 'glass-transition', []),
    'seed-story': ('roughness', 'glass-transition', []),
    'capillary': ('capillary', 'glass-transition', []),
    'barus': ('barus', 'constant', []),
    'ehd': ('ehd', 'constant', []),
    'edry-velocity': ('edry-velocity', 'glass-transition', []),
    'cavitation': ('cavitation', 'glass-transition', []),
    'liquid-inertia': ('liquid-inertia', 'glass-transition', []),
    'bridge-stretch': ('bridge-stretch', 'glass-transition', []),
    # two effects at once: asperity contact on two rough series and a capillary bridge everywhere
    'roughness-and-capillary': ('roughness+capillary', 'glass-transition', []),
    # a shear-thinning film: an effect outside the catalogue
    'shear-thinning': ('(outside)', 'glass-transition', []),
    # the edry-velocity data with a library that lacks it: an effect outside the library
    'outside-library': ('(outside)', 'glass-transition',
                        ['--effects', 'roughness,capillary,barus,ehd,cavitation,bridge-stretch,liquid-inertia']),
}


def seeds_of(spec):
    lo, hi = (int(x) for x in spec.split(':'))
    return range(lo, hi + 1)


def binomial_cdf(k, n, p):
    """P(X <= k) for X ~ Binomial(n, p)."""
    return sum(math.comb(n, j) * p ** j * (1 - p) ** (n - j) for j in range(k + 1))


def clopper_pearson(k, n, level=0.95):
    """The exact two-sided interval for a binomial rate from k successes in n trials."""
    a = (1 - level) / 2

    def crossing(g, target):  # the p in [0, 1] where the increasing g(p) reaches target, by bisection
        lo, hi = 0.0, 1.0
        for _ in range(60):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if g(mid) < target else (lo, mid)
        return (lo + hi) / 2

    # lower: P(X >= k) = a; upper: P(X <= k) = a, i.e. P(X > k) = 1 - a
    lower = 0.0 if k == 0 else crossing(lambda p: 1 - binomial_cdf(k - 1, n, p), a)
    upper = 1.0 if k == n else crossing(lambda p: 1 - binomial_cdf(k, n, p), 1 - a)
    return lower, upper


def scaled_design(path, scale, work):
    """The design at path with every hidden effect's strength times scale (a copy in work)."""
    if scale == 1:
        return path
    number = r'[-+]?[0-9.]+(?:[eE][-+]?[0-9]+)?'
    parameters = ('edry-reference-speed', 'contact-angle', 'bridge-volume', 'capillary-form',
                  'edry_reference_speed', 'contact_angle', 'bridge_volume', 'capillary_form')
    out, in_effects = [], False
    for line in open(path):
        if line.startswith('['):
            in_effects = line.strip() == '[truth.effects]'
        m = re.match(rf'^([a-z_-]+) = ({number})\s*$', line)
        if in_effects and m and m.group(1) not in parameters:
            line = f'{m.group(1)} = {float(m.group(2)) * scale!r}\n'
        line = re.sub(rf'model\.effects\.([a-z_-]+)=({number})',
                      lambda m: m.group(0) if m.group(1) in parameters
                      else f'model.effects.{m.group(1)}={float(m.group(2)) * scale!r}', line)
        out.append(line)
    copy = os.path.join(work, f'x{scale}_' + os.path.basename(path))
    with open(copy, 'w') as f:
        f.writelines(out)
    return copy


def one_run(pendular, work, name, seed, scale):
    hidden, baseline, extra = CASES[name]
    design = scaled_design(os.path.join(DESIGNS, ('edry-velocity' if name == 'outside-library' else name) + '.toml'),
                           scale, work)
    csv = os.path.join(work, f'{name}_{seed}.csv')
    subprocess.run([pendular, 'synthesize', '--design', design, '--seed', str(seed), '--out', csv],
                   check=True, capture_output=True)
    started = time.monotonic()
    r = subprocess.run([pendular, 'discrepancy', '--data', csv, '--baseline', baseline, '--json', '--quiet',
                        '--no-gp'] + extra, capture_output=True, text=True)
    wall_s = time.monotonic() - started
    if r.returncode != 0:
        row = {'seed': seed, 'error': r.stderr.strip()[-300:]}
    else:
        j = json.loads(r.stdout)
        row = {'seed': seed, 'decision': j['decision'], 'effect': j['effect'], 'ambiguous': j['ambiguous'],
               'gap_before': j['gap_before'], 'gap_after': j['gap_after'], 'notes': j['notes'],
               'points': len(j['points']), 'wall_s': round(wall_s, 2), 'effects': j['effects'],
               'remaining_discrepancy': j['remaining_discrepancy']}
        ids = j['confusion']['ids']
        if j['effect'] and hidden in ids and j['effect'] != hidden:
            # a wrong name: how confusable the workflow itself reported the two on this data
            row['confusion_with_hidden'] = j['confusion']['matrix'][ids.index(hidden)][ids.index(j['effect'])]
    print(name, seed, row.get('decision', 'error'), '+'.join(row.get('effects') or []) or row.get('ambiguous') or '',
          f"(|C| = {abs(row['confusion_with_hidden']):.2f})" if 'confusion_with_hidden' in row else '',
          file=sys.stderr, flush=True)
    return row


def summarise(name, rows):
    hidden = CASES[name][0]
    decisions = collections.Counter(r.get('decision', 'error') for r in rows)
    names = collections.Counter(r['effect'] for r in rows if r.get('effect'))
    if hidden and '+' in hidden:
        # two effects: named as the pair, or one named with the remaining discrepancy said
        rate_of, k = 'pair named', sum(1 for r in rows if '+'.join(r.get('effects') or []) == hidden)
    elif hidden and hidden != '(outside)':
        rate_of, k = 'named right', sum(1 for r in rows if r.get('effect') == hidden)
    else:
        rate_of, k = 'named (any)', sum(names.values())
    after = sorted(r['gap_after'] for r in rows if r.get('gap_after') is not None)
    before = sorted(r['gap_before'] for r in rows if 'gap_before' in r)
    lo, hi = clopper_pearson(k, len(rows))
    walls = sorted(r['wall_s'] for r in rows if 'wall_s' in r)
    return {'wall_s_median': walls[len(walls) // 2] if walls else None, 'wall_s_max': walls[-1] if walls else None,
            'pairs_named': sum(1 for r in rows if len(r.get('effects') or []) == 2),
            'remaining_said': sum(1 for r in rows if r.get('remaining_discrepancy')),
            'hidden': hidden, 'runs': len(rows), 'decisions': dict(decisions), 'named': dict(names),
            'rate_of': rate_of, 'count': k, 'rate_95': [lo, hi],
            'gap_before_median': before[len(before) // 2] if before else None,
            'gap_after_median': after[len(after) // 2] if after else None, 'rows': rows}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--pendular', required=True)
    ap.add_argument('--seeds', default='101:110')
    ap.add_argument('--designs', default=','.join(CASES))
    ap.add_argument('--jobs', type=int, default=1)
    ap.add_argument('--strength-scale', type=float, default=1.0)
    ap.add_argument('--out', default='discrepancy_study.json')
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix='pendular_study_')
    names = a.designs.split(',')
    for name in names:
        if name not in CASES:
            sys.exit(f"--designs: {name} is not a study design; allowed: {', '.join(CASES)}")
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futures = {name: [pool.submit(one_run, a.pendular, work, name, seed, a.strength_scale) for seed in seeds_of(a.seeds)]
                   for name in names}
        results = {name: summarise(name, [f.result() for f in fs]) for name, fs in futures.items()}
    with open(a.out, 'w') as f:
        json.dump(results, f, indent=1)
    print(f"{'design':16} {'hidden':15} runs  rate (95 % CI)                 decisions  (names)  "
          f"gap before -> after (medians)  pairs named, remaining said  wall s (median, max)")
    for name, r in results.items():
        lo, hi = r['rate_95']
        fmt_gap = lambda g: 'n/a' if g is None else f'{g:.2f}'
        print(f"{name:16} {str(r['hidden']):15} {r['runs']:4}  {r['rate_of']} {r['count']}/{r['runs']} "
              f"[{lo:.2f}, {hi:.2f}]  {r['decisions']}  {r['named']}  "
              f"{fmt_gap(r['gap_before_median'])} -> {fmt_gap(r['gap_after_median'])}  "
              f"{r['pairs_named']}, {r['remaining_said']}  "
              f"{r['wall_s_median']}, {r['wall_s_max']}")


if __name__ == '__main__':
    main()
