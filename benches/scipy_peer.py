"""A peer for the speed table: the same equations (spec/model.md, nominal, default regular sea)
written plainly as a researcher would, integrated by scipy's solve_ivp (Radau, LSODA) restarted at
every 1 ms controller sample, at the loosest tolerance that reaches the FMU's position error
against the reference trajectory F3. Prints wall times, real-time factors and the ratio.

Usage: python benches/scipy_peer.py --fmu target/fmu/HydroWave.fmu [--seconds 12]
"""
import argparse
import math
import pathlib
import time

import numpy as np
from scipy.integrate import solve_ivp

REF = pathlib.Path(__file__).resolve().parents[2] / "shared" / "reference" / "F3.csv"

# Defaults of model.md section 8.
rho, beta, cd = 870.0, 1.2e9, 0.678
ks, wn, zeta, xmax, ulim = 1e-4, 535.0, 0.52, 1e-3, 10.0
w_notch, s1, tan_phi = 2.8e-3, 0.4e-3, math.tan(0.9599311)
a_leak = math.pi * 6e-3 * 2e-6
dp_tr = 3e4
ap = math.pi / 4 * (0.05**2 - 0.03**2)
L, v0, gi = 0.5, 1e-4, 1e-13
m, fv, c_pto = 25.0, 1500.0, 1e4
ps, pt = 100e5, 0.0
kp, ki, kff, ts = 500.0, 100.0, 60.0, 1e-3
H, T, scale, ramp_t = 0.8, 8.0, 5.0, 10.0
amp, omega = H / scale / 2, 2 * math.pi / (T / math.sqrt(scale))


def area(s):
    if s <= 0:
        return a_leak
    if s <= s1:
        return w_notch * s + a_leak
    return w_notch * s + (s - s1) ** 2 * tan_phi + a_leak


def q(a, dp):
    return cd * a * math.sqrt(2 / rho) * dp / (dp * dp + dp_tr * dp_tr) ** 0.25


def rhs(t, x, u):
    xv, wv, pa, pb, y, v = x
    xo = min(max(xv, -xmax), xmax)
    apos, aneg = area(xo), area(-xo)
    qa = q(aneg, ps - pa) - q(apos, pa - pt)
    qb = q(apos, ps - pb) - q(aneg, pb - pt)
    va, vb = v0 + ap * (L / 2 - y), v0 + ap * (L / 2 + y)
    qi = gi * (pb - pa)
    return [wv, wn * wn * (ks * u - xv) - 2 * zeta * wn * wv,
            beta / va * (qa + ap * v + qi), beta / vb * (qb - ap * v - qi),
            v, (ap * (pb - pa) - fv * v - c_pto * v) / m]


def reference(t):
    g, dg = (1.0, 0.0) if t >= ramp_t else (0.5 * (1 - math.cos(math.pi * t / ramp_t)),
                                             math.pi / (2 * ramp_t) * math.sin(math.pi * t / ramp_t))
    return g * amp * math.sin(omega * t), dg * amp * math.sin(omega * t) + g * amp * omega * math.cos(omega * t)


def run_scipy(method, rtol, seconds):
    x = [0.0, 0.0, 50e5, 50e5, 0.0, 0.0]
    atol = [1e-3 * rtol, rtol, 1e7 * rtol, 1e7 * rtol, 0.1 * rtol, 0.1 * rtol]
    integ, positions = 0.0, []
    n = int(round(seconds / ts))
    for k in range(n):
        t = k * ts
        r, rd = reference(t)
        e = r - x[4]
        u_star = kp * e + integ + kff * rd
        u = min(max(u_star, -ulim), ulim)
        if abs(u_star) <= ulim:
            integ += ki * ts * e
        positions.append(x[4])
        sol = solve_ivp(rhs, (t, t + ts), x, method=method, rtol=rtol, atol=atol, args=(u,))
        x = list(sol.y[:, -1])
    return np.array(positions)


def run_fmu(fmu, seconds):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(fmu)
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier="HydroWave", instanceName="peer")
    vr = [v.valueReference for v in md.modelVariables if v.name == "position"]
    s.instantiate()
    s.setupExperiment()
    s.enterInitializationMode()
    s.exitInitializationMode()
    n = int(round(seconds / ts))
    pos = []
    t0 = time.perf_counter()
    for k in range(n):
        pos.append(s.getReal(vr)[0])
        s.doStep(k * ts, ts)
    wall = time.perf_counter() - t0
    s.terminate()
    s.freeInstance()
    return wall, np.array(pos)


def main():
    ap_ = argparse.ArgumentParser(description=__doc__)
    ap_.add_argument("--fmu", required=True)
    ap_.add_argument("--seconds", type=float, default=12.0)
    args = ap_.parse_args()
    ref = np.genfromtxt(REF, delimiter=",", names=True)["position"]
    n = int(round(args.seconds / ts))
    fmu_wall, fmu_pos = run_fmu(args.fmu, args.seconds)
    fmu_err = np.max(np.abs(fmu_pos - ref[:n]))
    print(f"scipy peer, default regular sea, first {args.seconds} s, controller restarts every 1 ms")
    print(f"{'integrator':<28} {'rtol':>8} {'wall [s]':>9} {'real-time x':>12} {'pos. err [m]':>13}")
    print(f"{'HydroWave FMU (fmpy loop)':<28} {'1e-4':>8} {fmu_wall:>9.3f} {args.seconds / fmu_wall:>12.1f} {fmu_err:>13.2e}")
    for method in ("Radau", "LSODA"):
        chosen = None
        for rtol in (1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9):
            t0 = time.perf_counter()
            pos = run_scipy(method, rtol, args.seconds)
            wall = time.perf_counter() - t0
            err = np.max(np.abs(pos - ref[:n]))
            chosen = (rtol, wall, err)
            if err <= max(fmu_err, 1e-9) * 1.5:
                break
        rtol, wall, err = chosen
        print(f"{'scipy solve_ivp ' + method:<28} {rtol:>8.0e} {wall:>9.3f} {args.seconds / wall:>12.1f} {err:>13.2e}"
              f"   FMU is {wall / fmu_wall:.0f}x faster")


if __name__ == "__main__":
    main()
