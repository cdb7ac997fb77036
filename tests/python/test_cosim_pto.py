"""Rig + a third-party PTO (pythonfmu) in two co-simulation engines from one shipped SSP.

Coupling tolerance, derived rather than chosen: both engines exchange values once per step h
(Jacobi, zero-order hold), so the PTO force the rig sees lags the rod by up to 2h. For a damper c
the force error is at most c * max|dv/dt| * 2h. The rig's position loop answers a load force
with a compliance C (largest position deviation per newton of a load step, measured below), so
the position error is at most about C * c * max|dv/dt| * 2h; the tests allow three times that."""
import pathlib
import sys

import numpy as np
import pytest
from fmpy import simulate_fmu

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "examples"))
from rigpto import build_pto_fmu, build_ssp, run_fmpy, run_libcosim  # noqa: E402

H = 1e-3
C_DAMPER = 2000.0
STOP = 20.0


@pytest.fixture(scope="session")
def pto_fmu(tmp_path_factory):
    return build_pto_fmu(tmp_path_factory.mktemp("pto"))


@pytest.fixture(scope="session")
def ssp_damper(fmu, pto_fmu, tmp_path_factory):
    return build_ssp(fmu, pto_fmu, tmp_path_factory.mktemp("ssp") / "rig_pto_damper.ssp", "damper")


@pytest.fixture(scope="session")
def ssp_hydraulic(fmu, pto_fmu, tmp_path_factory):
    return build_ssp(fmu, pto_fmu, tmp_path_factory.mktemp("ssp") / "rig_pto_hydraulic.ssp", "hydraulic")


@pytest.fixture(scope="session")
def tolerance(fmu):
    """3 C c max|dv/dt| 2h, with the compliance C measured on the FMU itself."""
    base = simulate_fmu(fmu, stop_time=STOP, step_size=H, output_interval=H,
                        start_values={"pto.damping": C_DAMPER}, output=["position", "velocity"])
    step = np.array([(0.0, 0.0), (12.0, 0.0), (12.0, 100.0), (STOP, 100.0)],
                    dtype=[("time", np.float64), ("pto_force", np.float64)])
    kicked = simulate_fmu(fmu, stop_time=STOP, step_size=H, output_interval=H, input=step,
                          start_values={"pto.damping": C_DAMPER}, output=["position"])
    compliance = np.max(np.abs(kicked["position"] - base["position"])) / 100.0
    accel = np.max(np.abs(np.diff(base["velocity"]))) / H
    tol = 3.0 * compliance * C_DAMPER * accel * 2 * H
    print(f"compliance {compliance:.3e} m/N, max dv/dt {accel:.3f} m/s2 -> tolerance {tol:.3e} m")
    assert tol < 1e-3
    return tol, base


def test_damper_pto_matches_the_rig_s_own_damper(ssp_damper, tolerance):
    tol, single = tolerance
    co = run_libcosim(ssp_damper, STOP, H)
    # The single FMU's row k is at time k h; the engines report after each step, at (k + 1) h.
    ref = np.interp(co["time"], single["time"], single["position"])
    dev = np.max(np.abs(co["position"] - ref))
    print(f"damper PTO (libcosim) vs pto.damping = {C_DAMPER}: max position difference {dev:.3e} m (tolerance {tol:.3e} m)")
    assert dev < tol


def test_both_engines_agree(ssp_damper, ssp_hydraulic, tolerance):
    tol, _ = tolerance
    for ssp in (ssp_damper, ssp_hydraulic):
        a = run_libcosim(ssp, STOP, H)
        b = run_fmpy(ssp, STOP, H)
        assert np.allclose(a["time"], b["time"])
        dev = np.max(np.abs(a["position"] - b["position"]))
        print(f"{ssp.name}: libcosim vs fmpy.ssp max position difference {dev:.3e} m")
        assert dev < tol


def test_hydraulic_pto_conserves_energy(ssp_hydraulic):
    names = ("mechanical_energy", "generator_energy", "loss_energy", "stored_energy", "high_pressure")
    r = run_libcosim(ssp_hydraulic, STOP, H, extra=names)
    mech = r["mechanical_energy"][-1]
    accounted = r["generator_energy"][-1] + r["loss_energy"][-1] + r["stored_energy"][-1]
    # What the rig delivered: its pto_power output F v, with F held over each step.
    rig_side = np.sum(r["pto_power"]) * H
    print(f"PTO: absorbed {mech:.2f} J = generator {r['generator_energy'][-1]:.2f} + losses {r['loss_energy'][-1]:.2f} "
          f"+ stored {r['stored_energy'][-1]:.2f} (residual {mech - accounted:.2e} J); rig delivered {rig_side:.2f} J")
    assert r["generator_energy"][-1] > 0.5 * mech
    assert r["high_pressure"][-1] > 30e5
    # Inside the PTO the balance is exact up to its integrator.
    assert abs(mech - accounted) < 1e-6 * mech
    # Across the coupling, the held force and the one-step lag cost a fraction of a percent.
    assert abs(rig_side - accounted) < 0.01 * mech
