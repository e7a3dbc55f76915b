#!/usr/bin/env python3
"""The SPH collision study of the seed's smooth steel pair (cases/sph-seed.toml, v0 = 0.205 m/s):
e against the particle spacing at the seed's C0 = 600 v0, against C0 (150 to 1200 v0) and against
the density scale k, the thin-film threshold, the start-up field and the contact law, each beside
the reference solver on the matched models. Runs `pendular sph-study` once per series (`run`), or
collects series already run (`collect`) into validation/studies/results/ as files whose names
begin with sph_, with a table of every run (sph_collision_runs.md) and the summary
(sph_collision_summary.json).

    python3 validation/studies/sph_collision_study.py run --pendular build/app/pendular --out /tmp/sph-studies [--jobs 2]
    python3 validation/studies/sph_collision_study.py collect --from /tmp/sph-studies --pendular build/app/pendular

One core per study (r-z collisions are below the size where threads pay); `--jobs 2` runs the long
spacing series beside the others. The 10 um runs dominate: two hours of the study's 2.5 core-hours.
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
CASE = os.path.join(ROOT, 'cases', 'sph-seed.toml')
RESULTS = os.path.join(HERE, 'results')
V0 = '0.205'

# name: the arguments of `pendular sph-study` beyond the case and the speed, as the stored study
# ran them, longest first (two jobs share the machine). Not in the stored study for their cost:
# 7.5 and 5 um (a 7.5 um collision needs more than 9 ms of simulated time, over an hour here; 5 um
# several hours); see docs/sph.md.
SERIES = {
    'c0_10_1200': ['--spacings', '10e-6', '--c0-factors', '1200'],
    'main': ['--spacings', '20e-6,15e-6,10e-6'],
    'c0_10': ['--spacings', '10e-6', '--c0-factors', '300'],
    'main12p5': ['--spacings', '12.5e-6'],
    'c0': ['--spacings', '20e-6,15e-6', '--c0-factors', '300,1200'],
    'c0low': ['--spacings', '15e-6', '--c0-factors', '150'],
    'k': ['--spacings', '15e-6', '--density-scales', '1,3'],
    'k20': ['--spacings', '20e-6', '--density-scales', '1'],
    'thin0.25': ['--spacings', '15e-6', '--set', 'sph.thin_film_gap=0.25'],
    'thin1.0': ['--spacings', '15e-6', '--set', 'sph.thin_film_gap=1.0'],
    'rest': ['--spacings', '15e-6', '--set', 'sph.start=rest'],
    'contact-kuwabara-kono': ['--spacings', '15e-6', '--set', 'model.contact=kuwabara-kono'],
    'contact-instantaneous': ['--spacings', '15e-6', '--set', 'model.contact=instantaneous'],
}
# what is analysed together: the runs of these series, copied into one study folder and analysed
# with `pendular sph-study --reanalyse` (file times kept: they give the older runs' wall times)
COMBINED = {
    'spacing': ['main', 'main12p5'],
    'c0': ['main', 'c0', 'c0_10', 'c0_10_1200', 'c0low'],
    'k': ['main', 'k', 'k20'],
    'thin_film_gap': ['main', 'thin0.25', 'thin1.0'],
    'start': ['rest'],
    'contact_kuwabara_kono': ['contact-kuwabara-kono'],
    'contact_instantaneous': ['contact-instantaneous'],
}


def run_series(pendular, out, name):
    folder = os.path.join(out, name)
    # the stored series were made when the density scale kept C0 (the film k times stiffer)
    command = [pendular, 'sph-study', CASE, '--v0', V0] + SERIES[name] + [
        '--set', 'sph.mass_scaling="sound-speed"', '--out', folder, '--quiet']
    subprocess.run(command, check=True)
    return name


def combine(pendular, source, name):
    """The runs of COMBINED[name] in one study folder under source/combined, analysed again."""
    target = os.path.join(source, 'combined', name)
    if os.path.exists(target):
        shutil.rmtree(target)
    os.makedirs(os.path.join(target, 'runs'))
    for series in COMBINED[name]:
        runs = os.path.join(source, series, 'runs')
        if not os.path.isdir(runs):
            print(f'{name}: no runs in {runs}', file=sys.stderr)
            continue
        for run in sorted(os.listdir(runs)):
            if name != 'spacing' and series == 'main' and run not in MAIN_RUNS_FOR[name]:
                continue
            dst = os.path.join(target, 'runs', run)
            if os.path.exists(dst):  # the same spacing, C0 and k with another setting: keep both
                dst = os.path.join(target, 'runs', run + '_' + series)
            shutil.copytree(os.path.join(runs, run), dst, copy_function=shutil.copy2)
    subprocess.run([pendular, 'sph-study', '--reanalyse', target], check=True, stdout=subprocess.DEVNULL)
    return target


# the C0 = 600 v0, k = 10 runs of the spacing series that the other comparisons share
MAIN_RUNS_FOR = {'c0': {'sph_dx20um_c600_k10', 'sph_dx15um_c600_k10', 'sph_dx10um_c600_k10'},
                 'k': {'sph_dx20um_c600_k10', 'sph_dx15um_c600_k10'},
                 'thin_film_gap': {'sph_dx15um_c600_k10'}}


def collect(pendular, source, made_by):
    os.makedirs(RESULTS, exist_ok=True)
    rows = []
    summary = {'case': os.path.relpath(CASE, ROOT), 'v0': float(V0), 'made_by': made_by,
               'series_run': {name: f"pendular sph-study cases/sph-seed.toml --v0 {V0} " + ' '.join(args)
                              for name, args in SERIES.items()},
               'combined': {}}
    for name in COMBINED:
        study = combine(pendular, source, name)
        with open(os.path.join(study, 'study.json')) as f:
            s = json.load(f)
        prefix = 'sph_seed_' + name
        shutil.copy(os.path.join(study, 'study.csv'), os.path.join(RESULTS, prefix + '_study.csv'))
        shutil.copy(os.path.join(study, 'study.json'), os.path.join(RESULTS, prefix + '_study.json'))
        for plot in ('sph_e.png', 'sph_pressure.png', 'sph_fields.png'):
            if os.path.exists(os.path.join(study, plot)) and name in ('spacing', 'c0'):
                shutil.copy(os.path.join(study, plot), os.path.join(RESULTS, prefix + '_' + plot[4:]))
        summary['combined'][name] = {
            'series': COMBINED[name], 'analysed_by': s.get('git_revision'), 'runs': s['runs'],
            'failures': s.get('failures', {}), 'e_extrapolated': s.get('e_extrapolated'),
            'e_extrapolated_sigma': s.get('e_extrapolated_sigma'),
            'e_extrapolated_unclipped': s.get('e_extrapolated_unclipped'),
            'e_vanishes_below_spacing': s.get('e_vanishes_below_spacing'),
            'extrapolations': s.get('extrapolations'), 'reference': s.get('reference')}
        for run in s['runs']:
            rows.append((name, run, s.get('reference_by_run', {}).get(run['folder'][5:], {})))
    with open(os.path.join(RESULTS, 'sph_collision_summary.json'), 'w') as f:
        json.dump(summary, f, indent=2)
        f.write('\n')
    refs = ['case', 'case_with_cavitation', 'constant_at_force_departure',
            'constant_at_thin_film_gap_with_cavitation', 'glass_transition_at_peak_pressure', 'rigid_film']
    with open(os.path.join(RESULTS, 'sph_collision_runs.md'), 'w') as f:
        f.write('# SPH collisions of the seed pair at v0 = 0.205 m/s, and the reference on the matched models\n\n')
        f.write('Made by validation/studies/sph_collision_study.py (' + made_by + '). Columns after the SPH\'s: e '
                'of the reference solver (truncated law at the SPH domain radius, the case\'s contact) with the '
                'case\'s P_gt = 9 MPa; the same with the cavitation effect at 1 atm; a constant h_min at the gap '
                'where the SPH force fell 10 % below the law; h_min at the thin-film gap with cavitation; '
                'P_gt = the SPH\'s peak pressure; no h_min (the rigid film).\n\n')
        f.write('| comparison | run | dx [um] | C0/v0 | k | e (SPH) | outcome | peak p [MPa] | closest gap [um] | wall [s] | '
                + ' | '.join(refs) + ' |\n')
        f.write('|' + '---|' * (10 + len(refs)) + '\n')
        for name, run, ref in rows:
            e = run['e']
            cells = [name, run['folder'][5:], f"{run['spacing'] * 1e6:.3g}", f"{run['c0_factor']:g}", f"{run['density_scale']:g}",
                     '—' if e is None else f'{e:.4f}', run['outcome'], f"{run['peak_pressure'] * 1e-6:.3g}",
                     f"{run['closest_gap'] * 1e6:.3g}", f"{run['wall_s']:.0f}"]
            for r in refs:
                cells.append(f"{ref[r]['e']:.3f}" if r in ref and 'e' in ref[r] else '—')
            f.write('| ' + ' | '.join(cells) + ' |\n')
    print(f'collected {len(rows)} runs into {RESULTS}')


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest='what', required=True)
    r = sub.add_parser('run')
    r.add_argument('--pendular', required=True)
    r.add_argument('--out', required=True)
    r.add_argument('--jobs', type=int, default=1)
    c = sub.add_parser('collect')
    c.add_argument('--from', dest='source', required=True)
    c.add_argument('--pendular', required=True, help='the build that analyses the runs again')
    c.add_argument('--made-by', default='', help='what ran the series (commits), recorded in the summary')
    args = parser.parse_args()
    if args.what == 'run':
        names = list(SERIES)
        with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
            for done in pool.map(lambda n: run_series(args.pendular, args.out, n), names):
                print(f'{done}: done', file=sys.stderr)
        collect(args.pendular, args.out, args.pendular)
    else:
        collect(args.pendular, args.source, args.made_by)


if __name__ == '__main__':
    main()
