#!/usr/bin/env python3
"""LIGGGHTS' own convergence in dt, measured by `pendular compare` (the README's example).

Exports one wet collision (stainless-steel-smooth at St = 12, LIGGGHTS' washino law with a
constant 20 um h_min) at five time steps with `pendular export liggghts`, runs Debian's liggghts on
each, writes the results file (St, e, dt, label) and runs `pendular compare` on it, with the plot.
Writes validation/studies/results/liggghts_compare.csv (the results file),
liggghts_compare.json (what `compare --json` prints) and liggghts_compare_error.png.

Usage: liggghts_compare.py --pendular build/app/pendular [--workdir DIR]
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import tempfile

CASE = ["--preset", "stainless-steel-smooth", "--set", "model.lubrication=washino",
        "--set", "model.min_separation=constant", "--set", "model.roughness=2e-5"]
ST = 12.0
DTS = [8e-8, 4e-8, 2e-8, 1e-8, 5e-9]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--pendular", required=True)
    parser.add_argument("--workdir")
    args = parser.parse_args()
    here = os.path.dirname(os.path.abspath(__file__))
    results = os.path.join(here, "results")
    work = args.workdir or tempfile.mkdtemp(prefix="pendular-liggghts-compare-")
    os.makedirs(work, exist_ok=True)
    rows = []
    for dt in DTS:
        path = os.path.join(work, f"in.dt{dt:g}")
        subprocess.run([args.pendular, "export", "liggghts", *CASE, "--St", repr(ST), "--dt", repr(dt), "--out", path],
                       check=True, capture_output=True)
        run = subprocess.run(["liggghts", "-in", path, "-log", path + ".log"], cwd=work, check=True,
                             capture_output=True, text=True)
        e = re.findall(r"^pendular-result e=(\S+) outcome=(\S+)$", run.stdout, re.M)[-1][0]
        rows.append(f"{ST!r},{e},{dt!r},LIGGGHTS 3.8 washino")
        print(f"dt = {dt:g} s: LIGGGHTS e = {e}")
    data = os.path.join(results, "liggghts_compare.csv")
    with open(data, "w") as f:
        f.write("# LIGGGHTS 3.8 (Debian) on inputs from `pendular export liggghts "
                + " ".join(CASE) + f" --St {ST!r} --dt DT`; written by validation/studies/liggghts_compare.py\n")
        f.write("St,e,dt,label\n" + "\n".join(rows) + "\n")
    plot = os.path.join(work, "plot")
    shutil.rmtree(plot, ignore_errors=True)
    out = subprocess.run([args.pendular, "compare", *CASE, "--data", data, "--plot", plot, "--json"], check=True,
                         capture_output=True, text=True).stdout
    j = json.loads(out)
    j["data"] = "validation/studies/results/liggghts_compare.csv"
    with open(os.path.join(results, "liggghts_compare.json"), "w") as f:
        json.dump(j, f, indent=2)
        f.write("\n")
    shutil.copy(os.path.join(plot, "compare_error.png"), os.path.join(results, "liggghts_compare_error.png"))
    for o in j["orders"]:
        print(f"observed order {o['order']:.3f} (se {o['order_se']}), largest |error| {j['max_abs_error']:.3e}")


if __name__ == "__main__":
    main()
