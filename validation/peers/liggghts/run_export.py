#!/usr/bin/env python3
"""`pendular export liggghts` run through LIGGGHTS itself.

For each case below, writes the LIGGGHTS input with `pendular export liggghts`, runs Debian's
`liggghts` on it, reads its `pendular-result e=... outcome=...` line and compares with
`pendular collide --solver dem --scheme plain` on the same case (LIGGGHTS' own scheme, the same dt
and read-out). Cases LIGGGHTS cannot run must be refused with exit status 2 and their reason.

Exit status 1 if an outcome differs, |e_LIGGGHTS - e_DEM| exceeds --tolerance (default 1e-10; the
peer script's agreement is about 1e-11), or a refusal is missing.

Usage: run_export.py --pendular build/app/pendular [--workdir DIR] [--tolerance 1e-10]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

WASHINO = ["--set", "model.lubrication=washino", "--set", "model.min_separation=constant"]
# (arguments of the case and impact): wet rebounds and sticks, dry, unequal spheres of two
# materials, other time steps, a rebound faster than the output stride
CASES = [
    ["--preset", "stainless-steel-smooth", "--St", "12", *WASHINO, "--set", "model.roughness=2e-5"],
    ["--preset", "alumina-smooth", "--v0", "0.35", *WASHINO, "--set", "model.roughness=8e-6"],
    ["--preset", "stainless-steel-smooth", "--St", "3", *WASHINO, "--set", "model.roughness=5e-6",
     "--set", "model.time_limit=0.02"],
    ["--preset", "alumina-44um", "--St", "60", "--set", "model.lubrication=none"],
    ["--preset", "chrome-steel-32.5um", "--St", "30", *WASHINO, "--set", "model.roughness=15e-6",
     "--set", "target.radius=0.008", "--set", "target.density=3900", "--set", "target.youngs_modulus=3.7e11",
     "--set", "target.poisson_ratio=0.22"],
    ["--preset", "stainless-steel-14um", "--St", "20", *WASHINO, "--set", "model.roughness=1.4e-5", "--dt", "4e-8"],
    # fast: out of the film again before the first output instant
    ["--preset", "stainless-steel-smooth", "--v0", "20", *WASHINO, "--set", "model.roughness=2e-5", "--dt", "1e-7"],
]
REFUSED = [  # (arguments, a text the reason must contain)
    (["--preset", "stainless-steel-smooth", "--St", "5"], "model.lubrication = davis"),
    (["--preset", "stainless-steel-smooth", "--St", "5", "--set", "model.lubrication=washino"],
     "model.min_separation = glass-transition"),
    (["--preset", "stainless-steel-smooth", "--St", "5", *WASHINO, "--set", "model.contact=kuwabara-kono"],
     "model.contact = kuwabara-kono"),
    (["--preset", "stainless-steel-smooth", "--St", "5", *WASHINO, "--set", "model.damping=limited"],
     "model.damping = limited"),
    (["--preset", "stainless-steel-smooth", "--St", "5", *WASHINO, "--set", "model.effects.capillary=1"],
     "[model.effects]"),
]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--pendular", required=True)
    parser.add_argument("--workdir")
    parser.add_argument("--tolerance", type=float, default=1e-10)
    args = parser.parse_args()
    workdir = args.workdir or tempfile.mkdtemp(prefix="pendular-export-")
    os.makedirs(workdir, exist_ok=True)
    failures = 0
    worst = 0.0
    for k, case in enumerate(CASES):
        path = os.path.join(workdir, f"in.export{k}")
        subprocess.run([args.pendular, "export", "liggghts", *case, "--out", path], check=True, capture_output=True)
        run = subprocess.run(["liggghts", "-in", path, "-log", os.path.join(workdir, f"log.export{k}")],
                             capture_output=True, text=True, cwd=workdir)
        found = re.findall(r"^pendular-result e=(\S+) outcome=(\S+)$", run.stdout, re.M)
        if run.returncode != 0 or len(found) != 1:
            print(f"case {k}: LIGGGHTS failed or printed no result:\n{run.stdout[-1500:]}")
            failures += 1
            continue
        e_lig, outcome_lig = float(found[0][0]), found[0][1]
        dem = json.loads(subprocess.run([args.pendular, "collide", *case, "--solver", "dem", "--scheme", "plain",
                                         "--json"], check=True, capture_output=True, text=True).stdout)
        diff = abs(e_lig - dem["e"])
        worst = max(worst, diff)
        ok = outcome_lig == dem["outcome"] and diff <= args.tolerance
        failures += not ok
        print(f"{'ok ' if ok else 'BAD'} {' '.join(case):<150} LIGGGHTS e={e_lig:.15g} {outcome_lig:<12} "
              f"DEM e={dem['e']:.15g} {dem['outcome']:<12} |diff| {diff:.1e}")
    for case, reason in REFUSED:
        out = subprocess.run([args.pendular, "export", "liggghts", *case, "--out", os.path.join(workdir, "in.bad")],
                             capture_output=True, text=True)
        ok = out.returncode == 2 and reason in out.stderr and not os.path.exists(os.path.join(workdir, "in.bad"))
        failures += not ok
        print(f"{'ok ' if ok else 'BAD'} refused: {out.stderr.strip()}")
    print(f"largest |e_LIGGGHTS - e_DEM| = {worst:.2e} (tolerance {args.tolerance:g}); {failures} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
