"""HydroWave.fmu as FMI 2.0 Model Exchange in fmpy: the importer's solver integrates the rig.

Stated agreement with the independent reference trajectories, at every 1 ms sample:
- fmpy's CVODE at rtol 1e-8: position within 1e-8 m, chamber pressures within 100 Pa;
- fmpy's CVODE at its default rtol 1e-5: within 2e-6 m and 0.1 bar;
- fmpy's explicit Euler at 1e-5 s (first order, so only short runs): within 3e-6 m and 0.1 bar.
Co-simulation meets the same 2e-6 m (test_reference_fmu.py asks 5e-5 m of the same data).
Also: time events at every controller sample, directional derivatives against finite differences,
FMU state round trips, and model exchange agreeing with co-simulation on an irregular sea."""
import ctypes as C

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi2 import FMU2Model

from conftest import load_reference

STATES = ["spool_position", "spool_velocity", "pressure_a", "pressure_b", "position", "velocity", "pump_pressure",
          "line_pressure", "bristle_deflection"]
N = len(STATES)


def at_samples(result, data, stop):
    """The row after the event at each reference sample time up to `stop`."""
    t = result["time"]
    rows = []
    for k, tk in enumerate(data["time"]):
        if tk > stop + 1e-12:
            break
        idx = np.flatnonzero(np.abs(t - tk) < 1e-9)
        assert len(idx), f"no result row at t = {tk}"
        rows.append((k, idx[-1]))
    return rows


def worst(result, data, stop, names=("position", "pressure_a", "pressure_b")):
    rows = at_samples(result, data, stop)
    return {c: max(abs(result[c][i] - data[c][k]) for k, i in rows) for c in names}


def simulate(fmu, name, stop=None, **kw):
    meta, data = load_reference(name)
    inp = None
    if "valve_command" in data.dtype.names:
        inp = np.array(list(zip(data["time"], data["valve_command"])),
                       dtype=[("time", float), ("valve_command", float)])
    stop = stop or meta["stop_time"]
    r = simulate_fmu(fmu, fmi_type=kw.pop("fmi_type", "ModelExchange"), start_values=meta["parameters"],
                     stop_time=stop, input=inp, output=["position", "pressure_a", "pressure_b", "command"], **kw)
    return r, data, stop


@pytest.mark.parametrize("name", ["F1", "F2", "F3"])
def test_cvode_at_tight_tolerance_meets_the_reference(fmu, name):
    r, data, stop = simulate(fmu, name, solver="CVode", relative_tolerance=1e-8, output_interval=1e-3)
    w = worst(r, data, stop)
    print(f"{name} ME CVODE rtol 1e-8: {w}")
    assert w["position"] < 1e-8 and w["pressure_a"] < 100 and w["pressure_b"] < 100, w


@pytest.mark.parametrize("name", ["F1", "F2"])
def test_cvode_at_its_default_tolerance_and_co_simulation_meet_the_reference(fmu, name):
    for kw in [dict(solver="CVode"), dict(fmi_type="CoSimulation")]:
        r, data, stop = simulate(fmu, name, output_interval=1e-3, **kw)
        w = worst(r, data, stop)
        print(f"{name} {kw}: {w}")
        assert w["position"] < 2e-6 and w["pressure_a"] < 1e4 and w["pressure_b"] < 1e4, (kw, w)


@pytest.mark.parametrize("name,stop", [("F1", None), ("F2", 0.5), ("F3", 1.0)])
def test_explicit_euler_at_a_small_step_meets_the_reference(fmu, name, stop):
    r, data, stop = simulate(fmu, name, stop=stop, solver="Euler", step_size=1e-5, output_interval=1e-5)
    w = worst(r, data, stop)
    print(f"{name} ME Euler 1e-5 s to {stop} s: {w}")
    assert w["position"] < 3e-6 and w["pressure_a"] < 1e4 and w["pressure_b"] < 1e4, w


# Correction terms with memory (a play on the command; the rod's rate inside a 4 mm play, taking
# 80 % of the PTO's 10 kN s/m damping away there): the plays move at controller samples, which
# are time events in model exchange.
MEMORY = {"correction.spool_1_form": 6240, "correction.spool_1_coefficient": -0.2,
          "correction.force_1_form": 7716, "correction.force_1_coefficient": 800.0}


# Friction on bristles (LuGre): the deflection is a ninth state, 0.3 mm at the Coulomb level.
BRISTLES = {"friction.coulomb": 150.0, "friction.static": 220.0, "friction.bristle_compliance": 2e-6,
            "friction.bristle_damping": 1500.0}


@pytest.mark.parametrize("extra,stop", [({}, 15.0), (MEMORY, 6.0), (BRISTLES, 6.0)],
                         ids=["plain", "with_plays", "on_bristles"])
def test_model_exchange_follows_co_simulation_on_an_irregular_sea(fmu, extra, stop):
    sv = {"reference.kind": 3, "wave.height": 1.5, "wave.period": 7.0, **extra}
    out = ["position", "command", "tracking_error"]
    cs = simulate_fmu(fmu, stop_time=stop, output_interval=1e-3, start_values=sv, output=out)
    me = simulate_fmu(fmu, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-8, stop_time=stop,
                      output_interval=1e-3, start_values=sv, output=out)
    # fmpy records both sides of each sample's event. Before it, `command` and `tracking_error`
    # still say what the valve had over the interval just ended: what co-simulation reads there.
    _, first = np.unique(me["time"], return_index=True)
    me_at = me[first]
    assert np.allclose(me_at["time"], cs["time"])
    assert np.max(np.abs(me_at["position"] - cs["position"])) < 2e-6
    assert np.max(np.abs(me_at["command"] - cs["command"])) < 1e-2
    assert np.max(np.abs(me_at["tracking_error"] - cs["tracking_error"])) < 2e-6


class Model:
    """A model-exchange instance driven by hand, as a Modelica tool would."""

    def __init__(self, md, unzipdir, params=None):
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        integer = {v.name for v in md.modelVariables if v.type == "Integer"}
        self.m = FMU2Model(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="HydroWave",
                           instanceName="me")
        self.m.instantiate()
        self.m.setupExperiment(startTime=0.0)
        self.m.enterInitializationMode()
        for k, v in (params or {}).items():
            if k in integer:
                self.m.setInteger([self.vr[k]], [int(v)])
            else:
                self.m.setReal([self.vr[k]], [v])
        self.m.exitInitializationMode()
        self.next_event = self.event()
        self.m.enterContinuousTimeMode()

    def event(self):
        info = self.m.newDiscreteStates()
        assert not info[0] and not info[1]
        return info[5] if info[4] else None

    def x(self):
        x = (C.c_double * N)()
        self.m.getContinuousStates(x, N)
        return np.array(x)

    def dx(self):
        d = (C.c_double * N)()
        self.m.getDerivatives(d, N)
        return np.array(d)

    def set_x(self, x):
        self.m.setContinuousStates((C.c_double * N)(*x), N)

    def euler_to(self, t_end, h=1e-6):
        t = self.time
        while t < t_end - 1e-15:
            dt = min(h, t_end - t)
            self.set_x(self.x() + dt * self.dx())
            t += dt
            self.m.setTime(t)
        self.time = t_end

    def run_to(self, t_end):
        """Integrates to `t_end`, handling every time event on the way."""
        while self.next_event is not None and self.next_event <= t_end + 1e-15:
            self.euler_to(self.next_event)
            self.m.enterEventMode()
            self.next_event = self.event()
            self.m.enterContinuousTimeMode()
        self.euler_to(t_end)

    time = 0.0


def test_every_controller_sample_is_a_time_event(md, unzipdir):
    m = Model(md, unzipdir, {"wave.height": 1.0})
    assert m.next_event == pytest.approx(1e-3, abs=1e-15)
    for k in range(1, 4):
        m.euler_to(m.next_event)
        m.m.enterEventMode()
        m.next_event = m.event()
        m.m.enterContinuousTimeMode()
        assert m.next_event == pytest.approx((k + 1) * 1e-3, abs=1e-15)
    m.m.terminate()
    m.m.freeInstance()


def test_a_dead_time_adds_its_breakpoints_as_time_events(md, unzipdir):
    m = Model(md, unzipdir, {"valve.dead_time": 0.4e-3})
    events = []
    while len(events) < 4:
        m.euler_to(m.next_event)
        m.m.enterEventMode()
        events.append(m.time)
        m.next_event = m.event()
        m.m.enterContinuousTimeMode()
    # Each sample's command reaches the valve 0.4 ms later; sample 0's holds from the start
    # (the command before t = 0 is taken as sample 0's).
    assert events == pytest.approx([1e-3, 1.4e-3, 2e-3, 2.4e-3], abs=1e-12)
    m.m.freeInstance()


def test_directional_derivatives_are_the_jacobian_of_the_derivatives(md, unzipdir):
    # Open loop at 2 V, 20.5 ms in: the spool is open, away from the kink of the areas at zero.
    m = Model(md, unzipdir, {"controller.mode": 0, "valve_command": 2.0})
    m.run_to(20.5e-3)
    x0, f0 = m.x(), m.dx()
    assert x0[0] > 1e-4
    by_name = {v.name: v for v in md.modelVariables}
    nominal = np.array([1.0 if by_name[s].nominal is None else float(by_name[s].nominal) for s in STATES])
    ders = [m.vr[f"der({s})"] for s in STATES]
    states = [m.vr[s] for s in STATES]
    for j in range(6):
        seed = np.zeros(N)
        seed[j] = 1.0
        jv = np.array(m.m.getDirectionalDerivative(ders, states, list(seed)))
        h = 1e-7 * nominal[j]
        xp = x0.copy()
        xp[j] += h
        m.set_x(xp)
        fd = (m.dx() - f0) / h
        m.set_x(x0)
        scale = np.abs(fd) + np.abs(jv) + 1e-9 * nominal / nominal[j]
        assert np.all(np.abs(jv - fd) <= 1e-3 * scale + 1e-6 * np.max(scale)), (STATES[j], jv, fd)
    m.m.freeInstance()


def test_an_fmu_state_round_trip_continues_bit_for_bit(md, unzipdir):
    a = Model(md, unzipdir, {"reference.kind": 3})
    a.euler_to(a.next_event)
    a.m.enterEventMode()
    a.next_event = a.event()
    a.m.enterContinuousTimeMode()
    state = a.m.serializeFMUstate(a.m.getFMUstate())
    a.euler_to(a.next_event)
    after = a.x()
    b = Model(md, unzipdir, {"reference.kind": 3})
    b.m.setFMUstate(b.m.deSerializeFMUstate(state))
    b.time, b.next_event = 1e-3, a.next_event
    b.euler_to(2e-3)
    assert np.array_equal(b.x(), after)
    for m in (a, b):
        m.m.freeInstance()


def test_what_the_importer_may_not_do_is_refused_and_changes_nothing(md, unzipdir):
    m = Model(md, unzipdir)
    before = m.m.serializeFMUstate(m.m.getFMUstate())
    with pytest.raises(Exception):
        m.m.setReal([m.vr["pto.damping"]], [5000.0])  # a parameter in continuous-time mode
    with pytest.raises(Exception):
        m.set_x([0.0] * 6 + [float("nan")])
    with pytest.raises(Exception):
        m.m.setTime(-1.0)
    assert m.m.serializeFMUstate(m.m.getFMUstate()) == before
    m.m.freeInstance()
