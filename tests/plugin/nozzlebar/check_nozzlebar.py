# SPDX-License-Identifier: GPL-3.0-or-later
"""Scene tests of fix sorter/nozzlebar through sorter-liggghts.

relax_sphere / relax_sphere_stiff / relax_clump / relax_clump_stiff:
    a body at rest in a uniform jet: its velocity against the drag ODE (paper eq. 9 to 12,
    evaluated here independently of the C++ code and integrated with scipy to 1e-10).
valve_timing: the valve opens at t1 and closes at t2; the body feels the jet exactly then.
parallel: clumps and spheres across the subdomain boundary in a 16-valve bar, np 1 against np 2.
bad_input: wrong keywords and files give clear errors naming the keyword or file and line (a jet
    field whose header announces more data lines than the file holds, when the fix is defined).
"""
import math
import os
import sys

import numpy as np
from scipy.integrate import solve_ivp

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, HERE)
import scene_runner as sr  # noqa: E402
import jet_fields  # noqa: E402

RHO_AIR, MU_AIR = 1.225, 1.7894e-5


def beta(slip, d, phi=1.0, phi_perp=1.0):
    """Eq. 9 and 12 with void fraction 1: F = beta (u_f - u_p), beta = rho/2 C_D |w| pi d^2 / 4."""
    if slip <= 0.0:
        cd_w = (8.0 / math.sqrt(phi_perp) + 16.0 / math.sqrt(phi)) * MU_AIR / (RHO_AIR * d)
    else:
        re = RHO_AIR * d * slip / MU_AIR
        cd = (8.0 / (re * math.sqrt(phi_perp)) + 16.0 / (re * math.sqrt(phi)) + 3.0 / (math.sqrt(re) * phi ** 0.75)
              + 0.42 * 10.0 ** (0.4 * (-math.log10(phi)) ** 0.2) / phi_perp)
        cd_w = cd * slip
    return 0.5 * RHO_AIR * cd_w * math.pi * d * d / 4.0


def drag_ode(mass, d, phi, phi_perp, jet, t_end, v0=0.0):
    """v(t) of dv/dt = beta(|u - v|) (u - v) / m with the air speed jet(t)."""
    rhs = lambda t, v: [beta(abs(jet(t) - v[0]), d, phi, phi_perp) * (jet(t) - v[0]) / mass]
    sol = solve_ivp(rhs, (0.0, t_end), [v0], method="LSODA", rtol=1e-10, atol=1e-13, dense_output=True,
                    max_step=t_end / 2000.0)
    sr.check(sol.success, "ODE solver failed: %s" % sol.message)
    return lambda t: sol.sol(t)[0]


def read_trace(path):
    data = np.loadtxt(path, comments="#", skiprows=1)
    return data


def staged(args, name):
    """A directory for generated inputs, outside the run directories (which run_scene recreates)."""
    path = os.path.join(args.workdir, "inputs", name)
    os.makedirs(path, exist_ok=True)
    return path


def uniform_field(args, name, speed, zmax):
    # Valve 0's local frame: a = y, b = -x, s = z + 0.01; the box covers the whole domain.
    path = os.path.join(staged(args, name), "uniform.jet")
    n_s = int(round((zmax + 0.01) / 0.002))
    jet_fields.uniform(path, speed, 0.002, (-0.01, -0.01, 0.0), (10, 10, n_s))
    return path


# d [m], rho [kg/m3], air speed [m/s], dt [s], steps, top of the field box [m]
SPHERE_CASES = {
    # A 4 mm polystyrene-foam bead: tau ~ 0.04 s, thousands of steps.
    "relax_sphere": (0.004, 50.0, 5.0, 1e-5, 10000, 0.4),
    # A 30 um bead: dt / tau ~ 2.4 at full slip, unstable for an explicit update (dt > 2 tau).
    "relax_sphere_stiff": (30e-6, 200.0, 2.0, 1e-3, 60, 0.15),
}


def relax_sphere(args, name):
    d, rho, speed, dt, steps, zmax = SPHERE_CASES[name]
    field = uniform_field(args, name, speed, zmax)
    variables = dict(dt=dt, steps=steps, d=d, rho=rho, t1=0.0, t2=1e3, zmax=zmax)
    run_dir, _ = sr.run_scene(args, HERE, "in.sphere", name, files=(field,), variables=variables)
    trace = read_trace(os.path.join(run_dir, "trace.txt"))
    t, z, vz = trace[:, 0], trace[:, 1], trace[:, 2]
    mass = rho * math.pi / 6.0 * d ** 3
    v = drag_ode(mass, d, 1.0, 1.0, lambda _t: speed, t[-1])
    compare(t, z, vz, v, speed, dt, mass / beta(speed, d), stiff=name.endswith("stiff"))


def compare(t, z, vz, v, speed, dt, tau0, stiff):
    """Full-step velocities against the ODE; in stiff cases also the half-step velocities (from positions)."""
    exact = np.array([v(ti) for ti in t])
    error = np.abs(vz - exact) / speed
    print("dt/tau at full slip %.3g; %d steps; largest error |v - v_ode| / u = %.3g %% at t = %.4g s"
          % (dt / tau0, len(t) - 1, 100 * error.max(), t[error.argmax()]))
    sr.check(np.all(vz <= speed * (1 + 1e-12)), "the body overtook the air: overshoot")
    sr.check(np.all(np.diff(vz) >= -1e-12 * speed), "the velocity did not rise monotonically")
    half = np.diff(z) / dt  # velocity Verlet: x_{n+1} - x_n = v_{n+1/2} dt
    t_half = 0.5 * (t[1:] + t[:-1])
    half_error = np.abs(half - np.array([v(ti) for ti in t_half])) / speed
    print("half-step velocities from positions: largest error %.3g %%" % (100 * half_error.max()))
    sr.check(half_error.max() < 0.01, "half-step velocity off the ODE by %.3g %% of u" % (100 * half_error.max()))
    if stiff:
        # LIGGGHTS reports the full-step velocity, the mean of the half steps around it: after a jump
        # of the slip it lags by up to about 8 % in the first step (doc: Restrictions); from then on it
        # must follow the ODE within 1 %.
        late = error[2:]
        print("full-step velocities from the second step on: largest error %.3g %%" % (100 * late.max()))
        sr.check(late.max() < 0.01, "full-step velocity off the ODE by %.3g %% of u after two steps" % (100 * late.max()))
        sr.check(vz[-1] > 0.99 * speed, "did not reach the air speed")
    else:
        sr.check(error.max() < 0.01, "velocity off the ODE by %.3g %% of u" % (100 * error.max()))
        sr.check(exact[-1] > 0.5 * speed, "the test run is too short to show the relaxation")


# rho [kg/m3], air speed [m/s], dt [s], steps
CLUMP_CASES = {
    "relax_clump": (50.0, 5.0, 1e-5, 8000),
    "relax_clump_stiff": (0.05, 3.0, 1e-3, 60),  # a featherweight clump: dt / tau ~ 4
}
CLUMP_SHAPE = (0.0042, 0.8, 0.7)  # d_v, phi, phi_perp as in in.clump


def relax_clump(args, name):
    rho, speed, dt, steps = CLUMP_CASES[name]
    zmax = 0.4 if name == "relax_clump" else 0.3
    inputs = staged(args, name)
    field = uniform_field(args, name, speed, zmax)
    schedule = os.path.join(inputs, "valves.txt")
    with open(schedule, "w") as f:
        f.write("# valve t_open t_close\n0 0.0 1000.0\n")
    run_dir, _ = sr.run_scene(args, HERE, "in.clump", name, files=(field, schedule),
                              variables=dict(dt=dt, steps=steps, rho=rho, zmax=zmax))
    trace = read_trace(os.path.join(run_dir, "trace.txt"))
    t, mass = trace[:, 0], trace[0, 1]
    vz = trace[:, 2:5]
    spin = max(np.abs(vz[:, 0] - vz[:, 1]).max(), np.abs(vz[:, 0] - vz[:, 2]).max(), np.abs(trace[:, 5:7]).max())
    print("clump mass %.6g kg; largest velocity difference between its spheres %.3g m/s" % (mass, spin))
    sr.check(spin < 1e-6 * speed, "the clump started to spin or drift sideways (%.3g m/s): torque not zero" % spin)
    d, phi, phi_perp = CLUMP_SHAPE
    v = drag_ode(mass, d, phi, phi_perp, lambda _t: speed, t[-1])
    # The centre of mass moves like its spheres (no rotation); positions: not traced, use velocities.
    stiff = name.endswith("stiff")
    exact = np.array([v(ti) for ti in t])
    error = np.abs(vz[:, 0] - exact) / speed
    tau0 = mass / beta(speed, d, phi, phi_perp)
    first = 2 if stiff else 0
    print("dt/tau at full slip %.3g; largest error %.3g %% (from step %d on)" % (dt / tau0, 100 * error[first:].max(), first))
    sr.check(error[first:].max() < 0.01, "clump velocity off the ODE by %.3g %% of u" % (100 * error[first:].max()))
    sr.check(np.all(vz[:, 0] <= speed * (1 + 1e-12)), "overshoot")
    if not stiff:
        sr.check(exact[-1] > 0.5 * speed, "the test run is too short to show the relaxation")


def valve_timing(args):
    """A bead at rest; valve 0 blows over [t1, t2) = [2 ms, 5 ms) at dt = 1e-5 s."""
    d, rho, speed, dt, steps, zmax = 0.002, 100.0, 30.0, 1e-5, 800, 0.1
    t1, t2 = 0.002, 0.005
    field = uniform_field(args, "valve_timing", speed, zmax)
    run_dir, screen = sr.run_scene(args, HERE, "in.sphere", "valve_timing", files=(field,),
                                   variables=dict(dt=dt, steps=steps, d=d, rho=rho, t1=t1, t2=t2, zmax=zmax))
    # The field's data is read when the valve first opens, not before.
    sr.check("loaded jet field uniform.jet for 1 valves at t = 0.002 s" in screen,
             "the field was not loaded at the opening (t1):\n" + screen[-1500:])
    trace = read_trace(os.path.join(run_dir, "trace.txt"))
    t, vz = trace[:, 0], trace[:, 2]
    n = np.rint(t / dt).astype(int)
    moving = n[vz != 0.0]
    sr.check(len(moving) > 0, "the valve never acted")
    sr.check(moving[0] == round(t1 / dt), "first push at step %d, expected %d (t1 = %g s)" % (moving[0], round(t1 / dt), t1))
    pushes = n[1:][np.diff(vz) > 0.0]
    sr.check(pushes[-1] == round(t2 / dt), "last push at step %d, expected %d (t2 = %g s): the closed valve still blew"
             % (pushes[-1], round(t2 / dt), t2))
    sr.check(np.all(np.diff(vz)[n[1:] > round(t2 / dt)] < 0.0), "after t2 still air must slow the bead")
    # The force of step n acts over [t_n - dt/2, t_n + dt/2]: the jet blows over [t1 - dt/2, t2 - dt/2].
    mass = rho * math.pi / 6.0 * d ** 3
    v = drag_ode(mass, d, 1.0, 1.0, lambda tt: speed if t1 - dt / 2 <= tt < t2 - dt / 2 else 0.0, t[-1])
    end = v(t[-1])
    print("first push at %.6f s, last at %.6f s; v(end) %.6g m/s, ODE %.6g m/s" % (moving[0] * dt, pushes[-1] * dt, vz[-1], end))
    sr.check(abs(vz[-1] - end) < 0.01 * end, "velocity after the opening off the ODE: %g vs %g" % (vz[-1], end))
    # One step more or less of jet would change it by about F dt / m: the check resolves the timing.
    one_step = beta(speed, d) * speed * dt / mass
    sr.check(abs(vz[-1] - end) < 0.25 * one_step, "timing error of a step or more: %g vs %g (one step %g)"
             % (vz[-1], end, one_step))


def bar_scene_inputs(args):
    """A 16-valve bar of Gaussian round jets blowing up at x = 0.075, as in the sorter."""
    inputs = staged(args, "bar")
    field = os.path.join(inputs, "round_jet.jet")
    jet_fields.round_jet(field)
    return (field,)


def parallel(args):
    files = bar_scene_inputs(args)
    runs = {}
    for np_ in (1, 2):
        run_dir, out = sr.run_scene(args, HERE, "in.bar", "bar_np%d" % np_, np=np_, files=files)
        with open(os.path.join(run_dir, "final.dump")) as f:
            lines = f.read().splitlines()
        start = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
        runs[np_] = (sorted(lines[start + 1:], key=lambda l: int(l.split()[0])), out)
    serial, parallel_rows = runs[1][0], runs[2][0]
    # Thermo's last column: force evaluations that sent sphere shares of a body to the other rank.
    split = [float(line.split()[-1]) for line in runs[2][1].splitlines() if line.strip().startswith("4400 ")]
    sr.check(split and split[-1] > 0, "no body was split between the ranks inside the jets: the scene tests nothing")
    print("np2: %d force evaluations pushed bodies split between the ranks" % split[-1])
    sr.check(len(serial) == len(parallel_rows) and len(serial) > 0,
             "np1 has %d atoms, np2 %d" % (len(serial), len(parallel_rows)))
    worst = 0.0
    for a, b in zip(serial, parallel_rows):
        va, vb = [float(x) for x in a.split()], [float(x) for x in b.split()]
        sr.check(va[0] == vb[0], "atom ids differ: %s / %s" % (a, b))
        worst = max(worst, max(abs(p - q) for p, q in zip(va[1:], vb[1:])))
    print("%d atoms; largest difference np1 / np2 in x, v: %.3g" % (len(serial), worst))
    sr.check(worst < 1e-9, "np2 differs from serial by %.3g" % worst)
    # The jets must actually have pushed: compare against the bodies' launch speed in the dump.
    lifted = sum(1 for row in serial if float(row.split()[6]) > 0.5)
    print("%d of %d atoms blown upwards (vz > 0.5 m/s)" % (lifted, len(serial)))
    sr.check(lifted > 0, "no body was blown upwards: the scene does not test the jets")


def bad_input(args):
    good = "field round_jet.jet origin 0.075 -0.09 -0.02 direction 0 0 1 pitch 0.01125 valves 16"
    files = bar_scene_inputs(args)
    bad = os.path.join(staged(args, "bad"), "bad.jet")
    with open(bad, "w") as f:
        f.write("format sorter-jet-field 1\nspacing 0.002\norigin 0 0 0\nsize 2 2 2\ncells 1\n0 0 0 1 nan 3\n")
    # The header alone announces 5 million cubes: refused when the fix is defined, before its box is
    # allocated; a box beyond the reader's 1e7 cubes is refused too.
    huge = os.path.join(staged(args, "bad"), "huge.jet")
    with open(huge, "w") as f:
        f.write("format sorter-jet-field 1\nspacing 0.002\norigin 0 0 0\nsize 500 500 20\ncells 5000000\n")
    vast = os.path.join(staged(args, "bad"), "vast.jet")
    with open(vast, "w") as f:
        f.write("format sorter-jet-field 1\nspacing 0.002\norigin 0 0 0\nsize 500 500 200\ncells 1\n0 0 0 0 0 1\n")
    cases = [
        (good + " colour red", "unknown keyword 'colour'"),
        ("field round_jet.jet origin 0.075 -0.09 -0.02 direction 0 0 1 valves 16",
         "keywords 'pitch p' and 'valves N' are required (the scene's valves)"),
        ("origin 0 0 0 direction 0 0 1 pitch 0.01125 valves 16", "keyword 'field FILE' is required"),
        ("field none.jet origin 0 0 0 direction 0 0 1 pitch 0.01125 valves 16", "none.jet: cannot open the jet field file"),
        (good + " pitch 1cm", "pitch expects a number, got '1cm'"),
        ("field round_jet.jet origin 0 0 0 direction 0 1 1 pitch 0.01125 valves 16", "the jet direction must be perpendicular to the bar axis"),
        (good + " open 16 0.0 0.01", "open 16: valve 16 does not exist (valves 0 to 15)"),
        (good + " shape type 1 0.004 1.3 1.0", "shape type 1: the sphericity must lie in (0, 1]"),
        (good + " shape type 2 0.004 0.9 1.0", "shape type 2: expected an atom type 1..1"),
        (good + " overlap max", "overlap expects 'sum' or 'largest', got 'max'"),
        # The data lines are read at the first opening: the error comes then, with file and line.
        ("field bad.jet origin 0 0 0 direction 0 0 1 pitch 0.01125 valves 16 open 0 0 1",
         "bad.jet:6: expected a velocity component [m/s] (a finite number), found 'nan'"),
        ("field huge.jet origin 0 0 0 direction 0 0 1 pitch 0.01125 valves 16",
         "huge.jet:5: 'cells 5000000' announces more data lines than the file holds: only 1 bytes follow, "
         "room for at most 0 (a data line takes at least 12 bytes"),
        ("field vast.jet origin 0 0 0 direction 0 0 1 pitch 0.01125 valves 16", "vast.jet:4: the box of 50000000 cubes is too large (at most 10000000)"),
    ]
    sr.check_bad_arguments(args, HERE, "in.bad", "sorter/nozzlebar", cases, files=files + (bad, huge, vast))
    # No valve opens: the bad data lines are never read (a scene without jets loads no field).
    _, screen = sr.run_scene(args, HERE, "in.bad", "bad_never_opened", files=(bad,),
                             variables=dict(arguments="field bad.jet origin 0 0 0 direction 0 0 1 pitch 0.01125 valves 16"))
    sr.check("loaded jet field" not in screen, "the field was loaded although no valve opens")
    print("no opening: the run ends normally and the field's data lines are never read")
    # The fix-order trap: defined after fix multisphere, its forces would miss half a kick.
    _, screen = sr.run_scene(args, HERE, "in.order", "bad_order", files=files, expect_failure=True)
    errors = [line for line in screen.splitlines() if line.startswith("ERROR")]
    sr.check(len(errors) == 1 and "define it before fix multisphere (bodies)" in errors[0],
             "fix order: expected the error, got %s" % errors)
    print("defined after fix multisphere -> %s" % errors[0])


if __name__ == "__main__":
    scenes = {name: lambda args: relax_sphere(args, args.scene) for name in SPHERE_CASES}
    scenes.update({name: lambda args: relax_clump(args, args.scene) for name in CLUMP_CASES})
    sr.run_scenes(__doc__, dict(scenes, valve_timing=valve_timing, parallel=parallel, bad_input=bad_input))
