#!/usr/bin/env python3
"""The SPH study of the seed's rough steel pair (32.5 um microspheres, v0 = 0.288 m/s, h0 = 220 um,
e_dry = 0.66, measured e = 0.161): the 3D pair with hemispherical asperities on both spheres in the
central and the interlocking alignment (cases/sph-rough-3d.toml), and the r-z ring proxy
(cases/sph-rough.toml) at the same domain radius, C0 and density scale and at finer spacings,
each beside the reference solver on the matched models. Runs `pendular sph-study` once per series
(`run`), or collects series already run (`collect`) into validation/studies/results/ as files whose
names begin with sph_rough_, with a table of every run (sph_rough_runs.md) and the summary
(sph_rough_summary.json, the series' study.json as `sph-study --json` prints them).

    python3 validation/studies/sph_rough_study.py run --pendular build/app/pendular --out /tmp/sph-rough [--jobs 2] [--series NAME ...]
    python3 validation/studies/sph_rough_study.py collect --from /tmp/sph-rough --made-by REV

One core per study (`sph.threads = 1`); the interlocking series is the longest (about 45 minutes).
Common to every series: R_d = 1 mm (half the seed's region, for the 3D cost; the reference is
truncated at the same radius) unless a series sets the seed's 2 mm; C0 = 300 v0 and k = 10 with C0
kept unless a series sets its own (docs/sph.md says what each costs in e). The *_k series measure
what that k costs: the same film stiffness (C0 = 300 sqrt(10) v0 at the liquid's density is the
stiffness of C0 = 300 v0 at ten times it) at k = 1, 10 and 20 with the stiffness kept, so k
changes the fluid's inertia alone, and sph-study fits e against k.

`collect` takes the series found in the source folder and keeps the stored summary's other series
as they were (each series records what made it), then rewrites the table of every run.
"""
import argparse
import concurrent.futures
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, '..', '..'))
RESULTS = os.path.join(HERE, 'results')
V0 = '0.288'
COMMON = ['--set', 'sph.domain_radius=1e-3', '--set', 'sph.threads=1']
C0_KEPT = ['--c0-factors', '300', '--density-scales', '10']


def stiffness_kept(density_scales):
    """The stiffness of C0 = 300 v0 at k = 10 with C0 kept, at these k with the stiffness kept."""
    return ['--c0-factors', '948.6832980505138', '--density-scales', density_scales, '--set',
            'sph.mass_scaling="stiffness"']


# name: (case, the arguments of `pendular sph-study` beyond the case, the speed and COMMON), longest first
SERIES = {
    'interlocking_3d': ('sph-rough-3d.toml',
                        C0_KEPT + ['--spacings', '24e-6,18e-6', '--set', 'sph.alignment="interlocking"']),
    'central_3d': ('sph-rough-3d.toml', C0_KEPT + ['--spacings', '30e-6,24e-6,18e-6', '--set', 'sph.alignment="central"']),
    'rings_rz': ('sph-rough.toml', C0_KEPT + ['--spacings', '16e-6,12e-6,8e-6']),
    # the seed's own region (R_d = 2 mm), beside the measurement: the ring proxy, and the 3D pair at its coarsest
    'central_3d_2mm': ('sph-rough-3d.toml', C0_KEPT + ['--spacings', '24e-6', '--set', 'sph.alignment="central"',
                                                       '--set', 'sph.domain_radius=2e-3']),
    'rings_rz_2mm': ('sph-rough.toml', C0_KEPT + ['--spacings', '12e-6,8e-6,6e-6', '--set', 'sph.domain_radius=2e-3']),
    # what k = 10 costs in e
    'interlocking_3d_k': ('sph-rough-3d.toml', stiffness_kept('1,10') + ['--spacings', '24e-6', '--set',
                                                                          'sph.alignment="interlocking"']),
    'central_3d_k': ('sph-rough-3d.toml', stiffness_kept('1,10,20') + ['--spacings', '30e-6', '--set',
                                                                       'sph.alignment="central"']),
    'rings_rz_k': ('sph-rough.toml', stiffness_kept('1,10,20') + ['--spacings', '16e-6,12e-6,8e-6']),
}


def run_series(pendular, out, name):
    case, args = SERIES[name]
    command = [pendular, 'sph-study', os.path.join(ROOT, 'cases', case), '--v0', V0] + COMMON + args + [
        '--out', os.path.join(out, name), '--quiet']
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    return name


REFERENCES = ['case', 'constant_at_tip_contact', 'glass_transition_at_peak_pressure', 'constant_at_thin_film_gap',
              'case_with_cavitation', 'rigid_film']


def collect(source, made_by):
    os.makedirs(RESULTS, exist_ok=True)
    summary_path = os.path.join(RESULTS, 'sph_rough_summary.json')
    summary = {'v0': float(V0), 'measured_e': 0.161, 'series': {}}
    if os.path.exists(summary_path):
        with open(summary_path) as f:
            stored = json.load(f)
        for name, series in stored['series'].items():  # a summary from before each series said what made it
            series.setdefault('made_by', stored.get('made_by', ''))
            summary['series'][name] = series
    found = [name for name in SERIES if os.path.exists(os.path.join(source, name, 'study.json'))]
    if not found:
        sys.exit(f'no series of {", ".join(SERIES)} in {source}')
    for name in found:
        case, args = SERIES[name]
        study = os.path.join(source, name)
        with open(os.path.join(study, 'study.json')) as f:
            s = json.load(f)
        summary['series'][name] = {'command': f'pendular sph-study cases/{case} --v0 {V0} ' + ' '.join(COMMON + args),
                                   'made_by': made_by, 'study': s}
        prefix = 'sph_rough_' + name
        shutil.copy(os.path.join(study, 'study.csv'), os.path.join(RESULTS, prefix + '_study.csv'))
        for plot in ('sph_e.png', 'sph_pressure.png', 'sph_fields.png'):
            if os.path.exists(os.path.join(study, plot)):
                shutil.copy(os.path.join(study, plot), os.path.join(RESULTS, prefix + '_' + plot[4:]))
        finest = min((r for r in s['runs'] if r['outcome'] != 'failed'), key=lambda r: r['spacing'], default=None)
        if finest is not None and os.path.exists(os.path.join(study, finest['folder'], 'sph_flow.png')):
            shutil.copy(os.path.join(study, finest['folder'], 'sph_flow.png'), os.path.join(RESULTS, prefix + '_flow.png'))
    summary['series'] = {name: summary['series'][name] for name in SERIES if name in summary['series']}
    with open(summary_path, 'w') as f:
        json.dump(summary, f, indent=2)
        f.write('\n')
    write_run_table(summary)
    print(f'collected {", ".join(found)} into {RESULTS}')


def write_run_table(summary):
    """sph_rough_runs.md: every run of every stored series, beside the reference on the matched models."""
    with open(os.path.join(RESULTS, 'sph_rough_runs.md'), 'w') as f:
        f.write('# SPH collisions of the seed\'s rough pair at v0 = 0.288 m/s (measured e = 0.161), and the reference '
                'on the matched models\n\n')
        f.write('Made by validation/studies/sph_rough_study.py; what made each series is below the table. R_d = 1 mm '
                '(series *_2mm: 2 mm). k: the density scale, with C0 kept (the film k times stiffer) or the '
                'stiffness kept (k changes the fluid\'s inertia alone). '
                'Columns after the SPH\'s: e of the reference solver (truncated law at R_d, Hertz with e_dry = 0.66) '
                'with the case\'s h_min = Ra = 32.5 um; h_min at the tips\' contact (2 r_m central and rings, r_m '
                'interlocking); P_gt = the SPH\'s peak pressure; h_min at the thin-film gap; the case with the '
                'cavitation effect at 1 atm; no h_min (the rigid film).\n\n')
        f.write('| series | run | dx [um] | C0 / v0 | k | kept | e (SPH) | outcome | peak p [MPa] | centre p [MPa] | '
                'closest gap [um] | wall [s] | ' + ' | '.join(REFERENCES) + ' |\n')
        f.write('|' + '---|' * (12 + len(REFERENCES)) + '\n')
        for name, series in summary['series'].items():
            s = series['study']
            kept = 'stiffness' if s.get('sph', {}).get('mass_scaling') == 'stiffness' else 'C0'
            for run in s['runs']:
                ref = s.get('reference_by_run', {}).get(run['folder'][5:], {})
                e = run['e']
                cells = [name, run['folder'][5:], f"{run['spacing'] * 1e6:.3g}", f"{run['c0_factor']:.4g}",
                         f"{run['density_scale']:.4g}", kept, '—' if e is None else f'{e:.4f}', run['outcome'],
                         f"{run['peak_pressure'] * 1e-6:.3g}",
                         '—' if run.get('peak_centre_pressure') is None else f"{run['peak_centre_pressure'] * 1e-6:.3g}",
                         f"{run['closest_gap'] * 1e6:.3g}", f"{run['wall_s']:.0f}"]
                for r in REFERENCES:
                    cells.append(f"{ref[r]['e']:.3f}" if r in ref and 'e' in ref[r] else '—')
                f.write('| ' + ' | '.join(cells) + ' |\n')
            for fit in s.get('density_scale_fits', []):
                f.write(f"| {name} | fit of e in k at {fit['spacing'] * 1e6:.3g} um | | | 1 | | "
                        f"{fit['e_at_real_density']:.4f} ± {fit['sigma']:.4f} | slope {fit['slope']:.2e} per unit k |"
                        + ' |' * (4 + len(REFERENCES)) + '\n')
        f.write('\n')
        for name, series in summary['series'].items():
            f.write(f"- {name}: `{series['command']}`, by {series['made_by']}\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest='what', required=True)
    r = sub.add_parser('run')
    r.add_argument('--pendular', required=True)
    r.add_argument('--out', required=True)
    r.add_argument('--jobs', type=int, default=1)
    r.add_argument('--series', nargs='+', choices=list(SERIES), default=list(SERIES), help='the series to run')
    c = sub.add_parser('collect')
    c.add_argument('--from', dest='source', required=True)
    c.add_argument('--made-by', default='', help='what ran the series (commits), recorded in the summary')
    args = parser.parse_args()
    if args.what == 'run':
        with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
            for done in pool.map(lambda n: run_series(args.pendular, args.out, n), args.series):
                print(f'{done}: done', file=sys.stderr)
        collect(args.out, args.pendular)
    else:
        collect(args.source, args.made_by)


if __name__ == '__main__':
    main()
