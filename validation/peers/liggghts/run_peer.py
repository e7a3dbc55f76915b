#!/usr/bin/env python3
"""LIGGGHTS as a peer of pendular's DEM.

For each case below, writes a LIGGGHTS-PUBLIC 3.8 input (Debian's `liggghts` package; installed
here when missing): two spheres head-on, Hertz with the case's e_dry, and for wet cases
`cohesion washino/capillary/viscous` with zero surface tension, the bridge reaching exactly h0
and `minSeparationDistanceRatio` = h_min / r* (a ratio to the reduced radius, whatever its
documentation suggests). It runs LIGGGHTS at the DEM's dt from the same starting gap, reads the
final velocities, and prints LIGGGHTS' e beside pendular's DEM (plain scheme, same dt, washino)
and pendular's reference (washino, and the seed's model: Davis, glass transition at 9 MPa).

Exit status 1 if any |e_LIGGGHTS - e_DEM| exceeds --tolerance (default 1e-5). LIGGGHTS' loop
time per step is printed beside pendular's DEM time per step, both measured in this run.

Usage: run_peer.py --pendular build/app/pendular [--workdir DIR] [--tolerance 1e-5]
"""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

# (preset, St, h_min [m] or None for a dry collision): St from 5 to 100, h_min from 5 to 20 um,
# each above its St_c with washino (so that all rebound); 10 collisions.
CASES = [
    ("stainless-steel-smooth", 12.0, 20e-6),
    ("stainless-steel-smooth", 15.0, 10e-6),
    ("stainless-steel-smooth", 25.0, 5e-6),
    ("stainless-steel-smooth", 50.0, 10e-6),
    ("stainless-steel-smooth", 100.0, 20e-6),
    ("chrome-steel-32.5um", 30.0, 15e-6),
    ("alumina-smooth", 6.0, 20e-6),
    ("alumina-smooth", 20.0, 5e-6),
    ("stainless-steel-smooth", 10.0, None),
    ("alumina-44um", 60.0, None),
]
DT = 1e-8

INPUT = """# written by pendular's validation/peers/liggghts/run_peer.py
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region domain block {xlo} {xhi} {lo} {hi} {lo} {hi} units box
create_box 1 domain
neighbor {skin} bin
neigh_modify delay 0
hard_particles yes
fix m1 all property/global youngsModulus peratomtype {E:.17g}
fix m2 all property/global poissonsRatio peratomtype {nu:.17g}
fix m3 all property/global coefficientRestitution peratomtypepair 1 {e_dry:.17g}
fix m4 all property/global coefficientFriction peratomtypepair 1 0.0
{wet}
timestep {dt:.17g}
fix integr all nve/sphere
create_atoms 1 single 0.0 0.0 0.0 units box
create_atoms 1 single {x2:.17g} 0.0 0.0 units box
set atom 1 diameter {d:.17g} density {rho:.17g} vx {v0:.17g}
set atom 2 diameter {d:.17g} density {rho:.17g}
variable v1 equal vx[1]
variable v2 equal vx[2]
thermo_modify format float %20.16g
thermo {steps}
run {steps}
print "RESULT ${{v1}} ${{v2}}"
"""

WET = """fix m5 all property/global surfaceLiquidContentInitial scalar {slc:.17g}
fix m6 all property/global surfaceTension scalar 0.0
fix m7 all property/global fluidViscosity scalar {mu:.17g}
fix m8 all property/global contactAngle peratomtype 0.0
fix m9 all property/global minSeparationDistanceRatio scalar {ratio:.17g}
fix m10 all property/global maxSeparationDistanceRatio scalar 1.1
pair_style gran model hertz tangential no_history cohesion washino/capillary/viscous
pair_coeff * *"""

DRY = """pair_style gran model hertz tangential no_history
pair_coeff * *"""


def ensure_liggghts():
    if shutil.which("liggghts"):
        return
    print("run_peer: installing Debian's liggghts package", flush=True)
    sudo = [] if os.geteuid() == 0 else ["sudo"]
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    subprocess.run(sudo + ["apt-get", "update", "-qq"], check=True, env=env)
    subprocess.run(sudo + ["apt-get", "install", "-y", "-qq", "--no-install-recommends", "liggghts"],
                   check=True, env=env)


def pendular(binary, args):
    out = subprocess.run([binary] + args + ["--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def case_args(preset, St, h_min):
    args = ["collide", "--preset", preset, "--St", repr(St)]
    if h_min is None:
        return args + ["--set", "model.lubrication=none"]
    return args + ["--set", "model.lubrication=washino", "--set", "model.min_separation=constant",
                   "--set", f"model.roughness={h_min!r}"]


def liggghts_e(case, v0, start_gap, t_run, h_min, workdir, tag):
    sphere, liquid = case["sphere"], case["liquid"]
    if case["target"] != {k: sphere[k] for k in case["target"]}:
        raise SystemExit("run_peer: unequal spheres are not supported by this peer script")
    r = sphere["radius"]
    r_star = r / 2
    h0 = liquid["film_thickness"]
    steps = int(math.ceil(t_run / DT))
    wet = DRY
    if h_min is not None:
        # washino's bridge exists while dist < distMax = 0.1 cbrt(volBond1000), with
        # volBond1000 = 0.05 (volLi1000 + volLj1000) and volL1000 = 1333.333333 pi r^3 content:
        # choose the content so that distMax = h0.
        slc = (10 * h0) ** 3 / (2 * 0.05 * 1333.333333 * math.pi * r ** 3)
        wet = WET.format(slc=slc, mu=liquid["viscosity"], ratio=h_min / r_star)
    box = 4 * r
    text = INPUT.format(xlo=-box, xhi=2 * r + start_gap + box + v0 * t_run, lo=-box, hi=box, skin=0.1 * r,
                        E=sphere["youngs_modulus"], nu=sphere["poisson_ratio"], e_dry=sphere["restitution_dry"],
                        wet=wet, dt=DT, x2=2 * r + start_gap, d=2 * r, rho=sphere["density"], v0=v0, steps=steps)
    path = os.path.join(workdir, f"in.{tag}")
    with open(path, "w") as f:
        f.write(text)
    run = subprocess.run(["liggghts", "-in", path, "-log", os.path.join(workdir, f"log.{tag}")],
                         capture_output=True, text=True, cwd=workdir)
    if run.returncode != 0:
        raise SystemExit(f"run_peer: LIGGGHTS failed on {path}:\n{run.stdout[-2000:]}")
    v1, v2 = [float(x) for x in re.findall(r"^RESULT (\S+) (\S+)", run.stdout, re.M)[-1]]
    loop = float(re.findall(r"Loop time of (\S+) on 1 procs for (\d+) steps", run.stdout)[-1][0])
    return (v2 - v1) / v0, loop / steps


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--pendular", required=True)
    parser.add_argument("--workdir")
    parser.add_argument("--tolerance", type=float, default=1e-5)
    args = parser.parse_args()
    ensure_liggghts()
    workdir = args.workdir or tempfile.mkdtemp(prefix="pendular-liggghts-")
    os.makedirs(workdir, exist_ok=True)
    print(f"LIGGGHTS peer, dt = {DT:g} s, work in {workdir}")
    print(f"{'preset':<24} {'St':>6} {'h_min/um':>8} {'e LIGGGHTS':>14} {'e DEM':>14} {'|diff|':>9} "
          f"{'e ref washino':>14} {'e ref seed':>11} {'LIG ns/step':>11} {'DEM ns/step':>11}")
    worst = 0.0
    for k, (preset, St, h_min) in enumerate(CASES):
        base = case_args(preset, St, h_min)
        started = time.perf_counter()
        dem = pendular(args.pendular, base + ["--solver", "dem", "--dt", repr(DT), "--readout", "paper"])
        dem_wall = time.perf_counter() - started
        ref = pendular(args.pendular, base)
        seed = pendular(args.pendular, ["collide", "--preset", preset, "--St", repr(St)])
        if dem["outcome"] != "rebound":
            raise SystemExit(f"run_peer: case {k} does not rebound; pick cases that do")
        # run LIGGGHTS a little past the DEM's read-out, when the spheres fly apart freely
        free_flight = (dem["dem"]["start_gap"] - dem["case"]["liquid"]["film_thickness"]) / dem["v0"]
        t_run = dem["t_final"] + free_flight + 2e-5
        e_lig, lig_step = liggghts_e(dem["case"], dem["v0"], dem["dem"]["start_gap"], t_run, h_min, workdir, str(k))
        diff = abs(e_lig - dem["e"])
        worst = max(worst, diff)
        dem_step = dem_wall / dem["dem"]["steps"]
        hm = "dry" if h_min is None else f"{h_min * 1e6:g}"
        print(f"{preset:<24} {St:>6g} {hm:>8} {e_lig:>14.10f} {dem['e']:>14.10f} {diff:>9.1e} "
              f"{ref['e']:>14.10f} {seed['e']:>11.6f} {lig_step * 1e9:>11.0f} {dem_step * 1e9:>11.1f}")
    print(f"largest |e_LIGGGHTS - e_DEM| = {worst:.2e} (tolerance {args.tolerance:g})")
    print("DEM ns/step is the whole `pendular collide` process (start-up included) over its steps;"
          " bench/bench_dem gives the loop alone.")
    return 0 if worst <= args.tolerance else 1


if __name__ == "__main__":
    sys.exit(main())
