"""The Python module against the program: the same numbers to the last bit, the same refusals.

Run by CTest with PYTHONPATH at build/python and PENDULAR_BIN the program."""
import csv
import json
import os
import subprocess
import threading

import numpy as np
import pytest

import pendular

BIN = os.environ["PENDULAR_BIN"]


def cli(*args):
    out = subprocess.run([BIN, *args], capture_output=True, text=True)
    return out


def cli_json(*args):
    out = cli(*args, "--json")
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def cli_refusal(*args):
    out = cli(*args)
    assert out.returncode == 2, out.stderr
    prefix = "pendular: bad input: "
    assert out.stderr.startswith(prefix)
    return out.stderr[len(prefix):].strip()


CASES = [  # (module call, the same on the command line)
    (lambda: pendular.preset("stainless-steel-smooth"), ["--preset", "stainless-steel-smooth"]),
    (lambda: pendular.preset("alumina-44um").set("model.min_separation", "constant"),
     ["--preset", "alumina-44um", "--set", "model.min_separation=constant"]),
    (lambda: pendular.preset("chrome-steel-14um").set("model.glass_transition_pressure", 2.5e7)
     .set("liquid.viscosity", 0.35), ["--preset", "chrome-steel-14um", "--set",
                                      "model.glass_transition_pressure=2.5e7", "--set", "liquid.viscosity=0.35"]),
    (lambda: pendular.default_case().set("model.contact", "kuwabara-kono"), ["--set", "model.contact=kuwabara-kono"]),
]


def test_presets_are_the_programs():
    names = [p["name"] for p in cli_json("presets")]
    assert pendular.presets() == names


@pytest.mark.parametrize("make,args", CASES)
@pytest.mark.parametrize("speed", [("St", 2.9), ("St", 7.5), ("v0", 0.43)])
def test_collide_equals_the_command_line_bit_for_bit(make, args, speed):
    name, value = speed
    r = pendular.collide(make(), **{name: value})
    j = cli_json("collide", *args, f"--{name}", repr(value))
    for key in ["St", "v0", "Ca", "e", "v_striker_final", "v_target_final", "closest_gap", "signed_outcome"]:
        assert getattr(r, key) == j[key], key  # exact: the same code on the same input
    assert r.outcome == j["outcome"]
    assert [(e.name, e.t, e.h, e.v) for e in r.events] == [(e["name"], e["t"], e["h"], e["v"]) for e in j["events"]]
    assert r.stats["steps"] == j["stats"]["steps"]


@pytest.mark.parametrize("solver,extra,cli_extra", [
    ("closed-form", {}, []),
    ("dem", {"dt": 2e-8, "scheme": "event-aware"}, ["--dt", "2e-08", "--scheme", "event-aware"]),
])
def test_other_solvers_equal_the_command_line(solver, extra, cli_extra):
    c = pendular.preset("stainless-steel-sandblasted")
    r = pendular.collide(c, St=4.2, solver=solver, **extra)
    j = cli_json("collide", "--preset", "stainless-steel-sandblasted", "--St", "4.2", "--solver", solver, *cli_extra)
    assert (r.e, r.outcome, r.v0) == (j["e"], j["outcome"], j["v0"])


def test_table_equals_the_command_lines_csv(tmp_path):
    St = np.geomspace(0.7, 40.0, 13)
    c = pendular.preset("stainless-steel-14um")
    t = pendular.table(c, St=St)
    out = tmp_path / "t.csv"
    spec = ",".join(repr(float(s)) for s in St)
    assert cli("table", "--preset", "stainless-steel-14um", "--St", spec, "--out", str(out)).returncode == 0
    rows = list(csv.DictReader(line for line in open(out) if not line.startswith("#")))
    assert len(rows) == len(St)
    for key in ["St", "v0", "e", "Ca", "closest_gap", "contact_duration", "max_overlap", "steps"]:
        assert isinstance(t[key], np.ndarray)
        np.testing.assert_array_equal(t[key], [float(r[key]) for r in rows], err_msg=key)
    assert list(t["outcome"]) == [r["outcome"] for r in rows]
    v = pendular.table(c, v0=t["v0"])  # the same speeds given as speeds
    np.testing.assert_array_equal(v["e"], t["e"])


def test_critical_equals_the_command_line():
    c = pendular.preset("alumina-smooth").set("model.glass_transition_pressure", 1.7e7)
    r = pendular.critical(c, rel_tol=1e-10)
    j = cli_json("critical", "--preset", "alumina-smooth", "--set", "model.glass_transition_pressure=1.7e7",
                 "--rel-tol", "1e-10")
    assert (r.St_c, r.v0_c, r.solves) == (j["St_c"], j["v0_c"], j["solves"])


def test_case_files_load_as_on_the_command_line(tmp_path):
    f = tmp_path / "c.toml"
    f.write_text(open(os.path.join(os.environ["PENDULAR_SOURCE_DIR"], "cases", "sph-seed.toml")).read())
    r = pendular.collide(pendular.load_case(str(f)), v0=0.3)
    assert r.e == cli_json("collide", "--case", str(f), "--v0", "0.3")["e"]


def test_set_returns_a_new_case():
    c = pendular.preset("stainless-steel-smooth")
    d = c.set("liquid.viscosity", 0.5)
    assert json.loads(c.json())["liquid"]["viscosity"] != json.loads(d.json())["liquid"]["viscosity"]
    assert json.loads(d.json())["liquid"]["viscosity"] == 0.5
    assert c.stokes_number(c.impact_speed(3.0)) == pytest.approx(3.0, rel=1e-14)  # rounding of two products


@pytest.mark.parametrize("call,args", [
    (lambda: pendular.preset("no-such-preset"), ["collide", "--preset", "no-such-preset", "--v0", "0.2"]),
    (lambda: pendular.default_case().set("liquid.viscosity", -2.0),
     ["collide", "--set", "liquid.viscosity=-2", "--v0", "0.2"]),
    (lambda: pendular.default_case().set("sphere.radius", 7), ["collide", "--set", "sphere.radius=7", "--v0", "0.2"]),
    (lambda: pendular.default_case().set("model.no_such_key", 1), ["collide", "--set", "model.no_such_key=1",
                                                                   "--v0", "0.2"]),
    (lambda: pendular.collide(pendular.default_case(), v0=30.0), ["collide", "--v0", "30"]),
    (lambda: pendular.collide(pendular.default_case(), St=3.0, v0=0.2), ["collide", "--St", "3", "--v0", "0.2"]),
    (lambda: pendular.collide(pendular.default_case(), v0=0.2, solver="rk4"), ["collide", "--v0", "0.2",
                                                                               "--solver", "rk4"]),
    (lambda: pendular.collide(pendular.default_case(), v0=0.2, solver="dem", dt=1e-4),
     ["collide", "--v0", "0.2", "--solver", "dem", "--dt", "1e-4"]),
    (lambda: pendular.critical(pendular.default_case(), rel_tol=0.5), ["critical", "--rel-tol", "0.5"]),
    (lambda: pendular.table(pendular.default_case(), St=[1.0, 1e12]), ["table", "--St", "1,1e12", "--out", "x.csv"]),
])
def test_bad_input_raises_value_error_with_the_programs_message(call, args):
    expected = cli_refusal(*args)
    with pytest.raises(ValueError) as info:
        call()
    assert str(info.value) == expected


def test_an_array_value_is_named_in_the_message():
    # the command line echoes its whole "1,-2" text; an array has none, so the value is named
    with pytest.raises(ValueError, match=r"^--St = -2 is out of range; allowed: finite values > 0$"):
        pendular.table(pendular.default_case(), St=[1.0, -2.0])


def test_numerical_failure_raises_a_runtime_error_with_the_solvers_diagnosis():
    # just above St_c the film's exit creeps: 1000 steps a phase at rtol 1e-14 are not enough
    args = ["--preset", "stainless-steel-smooth", "--set", "solver.max_steps=1000", "--set", "solver.rtol=1e-14"]
    out = cli("collide", *args, "--St", "2.2806923")
    assert out.returncode == 1
    c = pendular.preset("stainless-steel-smooth").set("solver.max_steps", 1000).set("solver.rtol", 1e-14)
    with pytest.raises(pendular.NumericalError) as info:
        pendular.collide(c, St=2.2806923)
    assert isinstance(info.value, RuntimeError)
    assert "pendular: numerical failure: " + str(info.value) == out.stderr.strip()


def test_solves_release_the_gil():
    c = pendular.preset("stainless-steel-smooth")
    done = threading.Event()
    worker = threading.Thread(target=lambda: (pendular.table(c, St=np.linspace(1.0, 30.0, 300)), done.set()))
    count = 0
    worker.start()
    while not done.is_set():
        count += 1  # runs only while the solving thread has let the interpreter go
    worker.join()
    assert count > 10000  # held through the table, this loop would run a handful of times
