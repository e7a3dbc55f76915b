#!/usr/bin/python3
"""PySPH as a peer of pendular's SPH module: transient Couette flow (rung 2),
Poiseuille flow (rung 3) and a planar squeeze film, each at two resolutions, in Debian's
python3-pysph (1.0b1) with the scheme pendular uses:

  Tait EOS (gamma 7), continuity with delta-SPH (Antuono, delta = 0.1, Bonet-Lok renormalised
  density gradient), the pairwise pressure term with no artificial viscosity, the Morris viscous
  term (0.01 h^2), Wendland C2 kernel at h = 1.3 dx, walls of boundary particles with Adami's
  pressure extrapolation and a per-pair mirror no-slip (u_b = 2 u_wall - u_a), PEC integrator with
  dt = min(0.25 h / (c0 + U), 0.125 h^2 / nu).

The same physical cases as pendular's tests and study (tests/test_sph_flows.cpp, bench/sph_study):
nu = 1e-3 m^2/s across 1 mm, C0 = 2 nu / h, u_max = C0 / 10; the squeeze film at Re = 0.02 with
0.5 % compressibility, L = 10 h. Prints a Markdown table of PySPH's error next to pendular's
(from `sph_study`, when --study is given) and writes it as JSON with --json; exits 1 if pendular's
error exceeds PySPH's by more than 0.01 on a channel or 0.02 on the squeeze film, or exceeds 3 %
(Couette), 5 % (Poiseuille) or 10 % (squeeze film).

  /usr/bin/python3 validation/peers/pysph/run_peer.py --study build/bench/sph_study [--quick]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from pysph.base.kernels import WendlandQuintic  # PySPH's name for the Wendland C2 kernel
from pysph.base.nnps import DomainManager
from pysph.base.utils import get_particle_array_wcsph
from pysph.solver.application import Application
from pysph.sph.basic_equations import ContinuityEquation, XSPHCorrection
from pysph.sph.equation import Equation, Group
from pysph.sph.integrator import PECIntegrator
from pysph.sph.integrator_step import IntegratorStep, WCSPHStep
from pysph.sph.wc.basic import (ContinuityEquationDeltaSPH, ContinuityEquationDeltaSPHPreStep,
                                MomentumEquation, TaitEOS)
from pysph.sph.wc.kernel_correction import GradientCorrection, GradientCorrectionPreStep
from pysph.sph.wc.transport_velocity import SolidWallPressureBC
from pysph.sph.wc.viscosity import LaminarViscosity

H_RATIO = 1.3


class MirrorNoSlip(Equation):
    """Morris viscous term against boundary particles with the per-pair mirror velocity
    u_b = 2 u_wall - u_a, so u_a - u_b = 2 (u_a - u_wall)."""

    def __init__(self, dest, sources, nu, eta=0.01):
        self.nu = nu
        self.eta = eta
        super().__init__(dest, sources)

    def loop(self, d_idx, s_idx, s_m, d_rho, s_rho, d_u, d_v, s_u, s_v, d_au, d_av, DWIJ, XIJ, R2IJ, HIJ):
        Fij = DWIJ[0] * XIJ[0] + DWIJ[1] * XIJ[1]
        tmp = s_m[s_idx] * 4 * self.nu * Fij / ((d_rho[d_idx] + s_rho[s_idx]) * (R2IJ + self.eta * HIJ * HIJ))
        d_au[d_idx] += tmp * 2.0 * (d_u[d_idx] - s_u[s_idx])
        d_av[d_idx] += tmp * 2.0 * (d_v[d_idx] - s_v[s_idx])


class PressureReaction(Equation):
    """On a boundary particle: the reaction of the fluid's pressure pair force,
    -m_f m_w (p_f / rho_f^2 + p_w / rho_w^2) grad_w W_wf (MomentumEquation's pair, reversed)."""

    def initialize(self, d_idx, d_fy):
        d_fy[d_idx] = 0.0

    def loop(self, d_idx, s_idx, d_m, s_m, d_p, s_p, d_rho, s_rho, d_fy, DWIJ):
        pij = s_p[s_idx] / (s_rho[s_idx] * s_rho[s_idx]) + d_p[d_idx] / (d_rho[d_idx] * d_rho[d_idx])
        d_fy[d_idx] += -d_m[d_idx] * s_m[s_idx] * pij * DWIJ[1]


class MovingWallStep(IntegratorStep):
    """A boundary moved at its own (constant) velocity."""

    def stage1(self, d_idx, d_x, d_y, d_u, d_v, dt):
        d_x[d_idx] += 0.5 * dt * d_u[d_idx]
        d_y[d_idx] += 0.5 * dt * d_v[d_idx]

    def stage2(self, d_idx, d_x, d_y, d_u, d_v, dt):
        d_x[d_idx] += 0.5 * dt * d_u[d_idx]
        d_y[d_idx] += 0.5 * dt * d_v[d_idx]


def make_array(name, x, y, dx, rho0, u=0.0, v=0.0):
    pa = get_particle_array_wcsph(name=name, x=x, y=y, m=rho0 * dx * dx, rho=rho0, h=H_RATIO * dx)
    pa.u[:] = u
    pa.v[:] = v
    for prop, stride in (("m_mat", 9), ("gradrho", 3)):
        pa.add_property(prop, stride=stride)
    for prop in ("wij", "fy"):
        pa.add_property(prop)
    return pa


class Film(Application):
    """Fluid between a lower wall (fixed) and an upper wall, periodic in x (channel) or open at
    x = +-L (squeeze film)."""

    def __init__(self, case, **kw):
        self.case = case
        self.ratios = []  # squeeze film: F / F_Stefan after each step in the measuring window
        super().__init__(**kw)

    def post_step(self, solver):
        c = self.case
        if c["kind"] != "squeeze" or solver.t < c["settle_time"]:
            return
        upper = [pa for pa in self.particles if pa.name == "upper"][0]
        h = c["width"] - c["V"] * solver.t
        self.ratios.append(float(np.sum(upper.fy)) / (2 * 4 * c["mu"] * c["V"] * c["length"] ** 3 / h ** 3))

    def create_domain(self):
        c = self.case
        if c["kind"] == "squeeze":
            return None
        return DomainManager(xmin=0.0, xmax=c["length"], periodic_in_x=True)

    def create_particles(self):
        c = self.case
        dx, width = c["dx"], c["width"]
        layers = int(np.ceil(2 * H_RATIO))
        if c["kind"] == "squeeze":
            xs = np.arange(-c["length"] + dx / 2, c["length"], dx)
            rows = int(round(width / dx))
            dz = width / rows
            fy = np.arange(dz / 2, width, dz)
            fx, fy = [a.ravel() for a in np.meshgrid(xs, fy)]
            fluid = make_array("fluid", fx, fy, dx, c["rho"])
            fluid.m[:] = c["rho"] * dx * dz
        else:
            xs = np.arange(dx / 2, c["length"], dx)
            fx, fy = [a.ravel() for a in np.meshgrid(xs, np.arange(dx / 2, width, dx))]
            fluid = make_array("fluid", fx, fy, dx, c["rho"])
        bx, by = [a.ravel() for a in np.meshgrid(xs, -dx / 2 - dx * np.arange(layers))]
        tx, ty = [a.ravel() for a in np.meshgrid(xs, width + dx / 2 + dx * np.arange(layers))]
        lower = make_array("lower", bx, by, dx, c["rho"])
        upper = make_array("upper", tx, ty, dx, c["rho"], u=c.get("upper_u", 0.0), v=c.get("upper_v", 0.0))
        return [fluid, lower, upper]

    def create_solver(self):
        from pysph.solver.solver import Solver
        c = self.case
        steps = {"fluid": WCSPHStep()}
        if c["kind"] == "squeeze":
            steps["upper"] = MovingWallStep()
        integrator = PECIntegrator(**steps)
        h = H_RATIO * c["dx"]
        dt = min(0.25 * h / (c["c0"] + c["u_scale"]), 0.125 * h * h / c["nu"])
        return Solver(kernel=WendlandQuintic(dim=2), dim=2, integrator=integrator, dt=dt, tf=c["t_end"],
                      pfreq=10**9, disable_output=True)

    def create_equations(self):
        c = self.case
        B = c["rho"] * c["c0"] ** 2 / 7.0
        walls = ["lower", "upper"]
        gx = c.get("g", 0.0)
        return [
            Group(equations=[TaitEOS(dest="fluid", sources=None, rho0=c["rho"], c0=c["c0"], gamma=7.0)], real=False),
            Group(equations=[SolidWallPressureBC(dest=w, sources=["fluid"], rho0=c["rho"], p0=7.0 * B, gx=gx)
                             for w in walls], real=False),
            Group(equations=[GradientCorrectionPreStep(dest="fluid", sources=["fluid"] + walls, dim=2)], real=False),
            Group(equations=[GradientCorrection(dest="fluid", sources=["fluid"] + walls),
                             ContinuityEquationDeltaSPHPreStep(dest="fluid", sources=["fluid"])]),
            Group(equations=[
                ContinuityEquation(dest="fluid", sources=["fluid"] + walls),
                ContinuityEquationDeltaSPH(dest="fluid", sources=["fluid"], c0=c["c0"], delta=0.1),
                MomentumEquation(dest="fluid", sources=["fluid"] + walls, c0=c["c0"], alpha=0.0, beta=0.0, gx=gx),
                LaminarViscosity(dest="fluid", sources=["fluid"], nu=c["nu"]),
                MirrorNoSlip(dest="fluid", sources=walls, nu=c["nu"]),
                XSPHCorrection(dest="fluid", sources=["fluid"], eps=0.0),
            ]),
            Group(equations=[PressureReaction(dest="upper", sources=["fluid"])]),
        ]


def run_case(case):
    app = Film(case, fname=case["name"], output_dir=tempfile.mkdtemp(prefix="pysph_peer_"))
    app.setup(argv=["--disable-output", "-q"])  # builds and compiles (not timed)
    start = time.time()
    app.solve()
    elapsed = time.time() - start
    arrays = {pa.name: pa for pa in app.particles}
    steps = app.solver.count
    n = sum(pa.get_number_of_particles() for pa in app.particles)
    return arrays, elapsed, steps * n / elapsed, app.ratios


def channel_case(kind, across):
    width, nu, rho = 1e-3, 1e-3, 1000.0
    dx = width / across
    c0 = 2 * nu / (H_RATIO * dx)
    u = 0.1 * c0
    case = dict(kind=kind, name=f"{kind}{across}", dx=dx, width=width, length=12 * dx, nu=nu, rho=rho, c0=c0,
                u_scale=u)
    if kind == "couette":
        case.update(upper_u=u, t_end=0.1 * width * width / nu)
    else:
        case.update(g=8 * nu * u / width ** 2, t_end=1.5 * width * width / nu)
    return case


def squeeze_case(gap_over_dx):
    dx, V, rho = 1e-5, 1e-3, 1000.0
    gap = gap_over_dx * dx
    L = 10 * gap
    mu = rho * V * gap / 0.02
    p_max = 6 * mu * V * L * L / gap ** 3
    c0 = np.sqrt(p_max / (rho * 0.005))
    # starts at 1.03 gap, measured (averaged) while the gap closes to 0.97 gap, as pendular's study
    return dict(kind="squeeze", name=f"squeeze{gap_over_dx}", dx=dx, width=1.03 * gap, length=L, nu=mu / rho,
                rho=rho, c0=c0, u_scale=7.5 * V, upper_v=-V, t_end=0.06 * gap / V, settle_time=0.02 * gap / V, gap=gap,
                V=V, mu=mu)


def couette_exact(V, nu, L, y, t):
    u = V * y / L
    for n in range(1, 400):
        u = u + 2 * V * (-1) ** n / (n * np.pi) * np.sin(n * np.pi * y / L) * np.exp(-(n * np.pi) ** 2 * nu * t / L ** 2)
    return u


def poiseuille_exact(g, nu, L, y, t):
    u = g * y * (L - y) / (2 * nu)
    for n in range(1, 801, 2):
        u = u - 4 * g * L ** 2 / (nu * (n * np.pi) ** 3) * np.sin(n * np.pi * y / L) * np.exp(-(n * np.pi) ** 2 * nu * t / L ** 2)
    return u


def pendular_numbers(study, which, resolutions, index=-1):
    """Number `index` of the last column of each row of `sph_study which res...` (Markdown)."""
    out = subprocess.run([study, which] + [str(r) for r in resolutions], check=True, capture_output=True,
                         text=True).stdout
    rows = [line for line in out.splitlines() if line.startswith("| ") and line[2].isdigit()]
    return [float(r.strip(" |").split("|")[-1].split()[index]) for r in rows]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--study", required=True, help="pendular's bench/sph_study, for the side-by-side numbers")
    parser.add_argument("--quick", action="store_true", help="the coarse resolution only")
    parser.add_argument("--json", help="write the results here as JSON")
    args = parser.parse_args()
    across = [10] if args.quick else [10, 20]
    gaps = [5] if args.quick else [5, 10]
    results = []
    for kind in ("couette", "poiseuille"):
        # Couette: the study's error at t = 0.1 L^2 / nu, the time PySPH runs to
        index = 1 if kind == "couette" else -1
        pendular = pendular_numbers(args.study, kind, across, index)
        for n, mine in zip(across, pendular):
            c = channel_case(kind, n)
            arrays, elapsed, rate, _ = run_case(c)
            f = arrays["fluid"]
            if kind == "couette":
                exact = couette_exact(c["upper_u"], c["nu"], c["width"], f.y, c["t_end"])
                scale = c["upper_u"]
            else:
                exact = poiseuille_exact(c["g"], c["nu"], c["width"], f.y, c["t_end"])
                scale = 0.1 * c["c0"]
            err = float(np.max(np.abs(f.u - exact)) / scale)
            results.append(dict(case=kind, resolution=n, pysph=err, pendular=mine, pysph_seconds=elapsed,
                                pysph_particle_steps_per_s=rate))
    pendular = pendular_numbers(args.study, "plates", gaps)
    for n, mine in zip(gaps, pendular):
        c = squeeze_case(n)
        _, elapsed, rate, ratios = run_case(c)  # F / F_Stefan (both halves), averaged as pendular's
        results.append(dict(case="squeeze", resolution=n, pysph=abs(float(np.mean(ratios)) - 1.0),
                            pendular=abs(mine - 1.0), pysph_seconds=elapsed,
                            pysph_particle_steps_per_s=rate))
    print("| case | resolution | PySPH error | pendular error | PySPH particle-steps/s |")
    print("|---|---|---|---|---|")
    for r in results:
        print(f"| {r['case']} | {r['resolution']} | {r['pysph']:.4f} | {r['pendular']:.4f} | "
              f"{r['pysph_particle_steps_per_s']:.3g} |")
    if args.json:
        with open(args.json, "w") as out:
            json.dump(results, out, indent=2)
    # the same scheme in two codes: pendular must be at least as accurate as its peer, to 0.01 on
    # the channels and to 0.02 on the squeeze film, whose reference (p = 0 at the rim) itself
    # misses an O(h / L) exit resistance of about that size at L = 10 h (README, rung 5)
    # misses an O(h / L) exit resistance of about that size at L = 10 h (README, rung 5); and
    # never worse than the ladder's own tolerances (3 % channels at 20 across, 10 % squeeze at 5 h)
    def allowance(r):
        return 0.02 if r["case"] == "squeeze" else 0.01
    ceiling = {"couette": 0.03, "poiseuille": 0.05, "squeeze": 0.10}
    worse = [r for r in results if r["pendular"] > min(r["pysph"] + allowance(r), ceiling[r["case"]])]
    for r in worse:
        print(f"pendular is less accurate than PySPH (or its ceiling) on {r['case']} at {r['resolution']}",
              file=sys.stderr)
    return 1 if worse else 0


if __name__ == "__main__":
    sys.exit(main())
