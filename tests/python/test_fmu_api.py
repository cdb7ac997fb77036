"""The FMU as importers use it: fmpy validate and simulate_fmu, fixed and variable
communication steps, inputs, FMU state get/set and serialization, several instances, and calls
out of order."""
import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from conftest import load_reference

FMI_ERROR = 3


def test_fmpy_validate_reports_nothing(fmu):
    problems = validate_fmu(fmu)
    assert problems == [], problems


def test_simulate_fmu_fixed_steps_tracks_the_regular_sea(fmu):
    res = simulate_fmu(fmu, stop_time=15.0, step_size=1e-3, output_interval=1e-3)
    after = res["time"] >= 10.0
    amp = 0.08
    err = np.max(np.abs(res["tracking_error"][after]))
    assert err < 0.0225 * amp, err
    assert np.max(np.abs(res["command"])) < 10.0


def test_variable_communication_steps_give_the_same_trajectory(rig_factory):
    """The controller keeps its own 1 ms grid, so communication steps of any size (here random,
    0.13-4.7 ms) give the fixed-step trajectory to within the integration tolerance."""
    fixed = rig_factory(name="fixed")
    var = rig_factory(name="variable")
    rng = np.random.default_rng(7)
    t_end = 12.0
    times, pos_var = [], []
    while var.t < t_end - 1e-12:
        h = min(rng.uniform(0.13e-3, 4.7e-3), t_end - var.t)
        var.step(h)
        times.append(var.t)
        pos_var.append(var.get(["position"])[0])
    # The fixed-step run sampled at the same instants (stepping to each of them).
    pos_fixed = []
    for t in times:
        while fixed.t < t - 1e-12:
            fixed.step(min(1e-3, t - fixed.t))
        pos_fixed.append(fixed.get(["position"])[0])
    dev = np.max(np.abs(np.array(pos_var) - np.array(pos_fixed)))
    print(f"variable vs fixed communication steps: max position difference {dev:.3e} m")
    assert dev < 2e-6


def test_simulate_fmu_with_an_input_reproduces_the_valve_step(fmu):
    meta, ref = load_reference("F1")
    # A step as fmpy expects it: the time repeated at the discontinuity.
    signal = np.array([(0.0, 0.0), (0.01, 0.0), (0.01, 5.0), (0.06, 5.0)],
                      dtype=[("time", np.float64), ("valve_command", np.float64)])
    start = {k: v for k, v in meta["parameters"].items()}
    res = simulate_fmu(fmu, stop_time=0.06, step_size=1e-3, output_interval=1e-3, input=signal,
                       start_values=start, output=["position", "spool_position", "command"])
    pos = np.interp(ref["time"], res["time"], res["position"])
    dev = np.max(np.abs(pos - ref["position"]))
    assert dev < 5e-5, dev
    assert res["command"][-1] == 5.0


def run_outputs(rig, n, h=1e-3, names=("position", "velocity", "pressure_a", "pressure_b", "command")):
    out = []
    for _ in range(n):
        rig.step(h)
        out.append(rig.get(list(names)))
    return np.array(out)


def test_get_and_set_state_replays_bit_for_bit(rig_factory):
    rig = rig_factory()
    run_outputs(rig, 1500)
    state = rig.slave.getFMUstate()
    t0 = rig.t
    a = run_outputs(rig, 1000)
    rig.slave.setFMUstate(state)
    rig.t = t0
    b = run_outputs(rig, 1000)
    rig.slave.freeFMUstate(state)
    assert np.array_equal(a, b)


def test_serialized_state_continues_bit_for_bit_in_a_new_instance(rig_factory):
    rig = rig_factory(name="first", params={"reference.kind": 1, "initial.position": -0.185, "valve.dead_time": 0.0035})
    run_outputs(rig, 700)
    state = rig.slave.getFMUstate()
    data = rig.slave.serializeFMUstate(state)
    t0 = rig.t
    a = run_outputs(rig, 800)
    other = rig_factory(name="second")
    restored = other.slave.deSerializeFMUstate(data)
    other.slave.setFMUstate(restored)
    other.t = t0
    b = run_outputs(other, 800)
    assert np.array_equal(a, b)
    # A corrupt or truncated buffer is refused.
    bad = bytearray(data)
    bad[len(bad) // 2] ^= 0xFF
    with pytest.raises(FMICallException):
        other.slave.deSerializeFMUstate(bytes(bad))
    with pytest.raises(FMICallException):
        other.slave.deSerializeFMUstate(bytes(data[: len(data) - 9]))


def test_two_instances_in_one_process_do_not_interfere(rig_factory):
    solo_a = run_outputs(rig_factory(name="solo_a"), 600)
    solo_b = run_outputs(rig_factory(name="solo_b", params={"pto.damping": 2000.0, "wave.height": 1.2}), 600)
    a = rig_factory(name="a")
    b = rig_factory(name="b", params={"pto.damping": 2000.0, "wave.height": 1.2})
    ia, ib = [], []
    for _ in range(600):
        ia.append(run_outputs(a, 1)[0])
        ib.append(run_outputs(b, 1)[0])
    assert np.array_equal(np.array(ia), solo_a)
    assert np.array_equal(np.array(ib), solo_b)
    assert not np.array_equal(solo_a, solo_b)


def expect_error(call):
    with pytest.raises(FMICallException) as e:
        call()
    assert e.value.status == FMI_ERROR
    return e.value


def test_calls_out_of_order_return_error_and_leave_the_instance_usable(md, unzipdir):
    from conftest import Rig
    from fmpy.fmi2 import FMU2Slave

    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="HydroWave", instanceName="abuse")
    s.instantiate()
    vr_pos = [v.valueReference for v in md.modelVariables if v.name == "position"]
    expect_error(lambda: s.doStep(0.0, 1e-3))           # before initialisation
    expect_error(lambda: s.getReal(vr_pos))             # outputs before initialisation mode
    expect_error(lambda: s.exitInitializationMode())    # not in initialisation mode
    s.setupExperiment()
    s.enterInitializationMode()
    expect_error(lambda: s.setupExperiment())           # too late
    expect_error(lambda: s.doStep(0.0, 1e-3))           # still initialising
    s.exitInitializationMode()
    expect_error(lambda: s.doStep(0.5, 1e-3))           # wrong communication point
    expect_error(lambda: s.doStep(0.0, -1e-3))          # negative step
    expect_error(lambda: s.doStep(0.0, 0.0))            # zero step
    expect_error(lambda: s.getReal([99999]))            # unknown value reference
    vr_mass = [v.valueReference for v in md.modelVariables if v.name == "load.mass"]
    expect_error(lambda: s.setReal(vr_mass, [30.0]))    # fixed after initialisation
    s.doStep(0.0, 1e-3)                                 # still usable
    s.terminate()
    expect_error(lambda: s.doStep(1e-3, 1e-3))          # after terminate
    s.freeInstance()
    _ = Rig


def test_out_of_range_parameters_are_refused_with_a_message_naming_them(rig_factory):
    rig = rig_factory(name="ranges")
    rig.messages.clear()
    expect_error(lambda: rig.slave.setReal([rig.vr("pto.damping")], [-5.0]))
    assert any("pto.damping" in m and "-5" in m for _, _, m in rig.messages), rig.messages
    expect_error(lambda: rig.slave.setReal([rig.vr("valve_command")], [float("nan")]))
    # The rejected calls changed nothing: the run continues as an untouched one does.
    ref = run_outputs(rig_factory(name="untouched"), 300)
    assert np.array_equal(run_outputs(rig, 300), ref)


def test_initialisation_checks_relations_between_parameters(md, unzipdir):
    from fmpy.fmi2 import FMU2Slave

    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="HydroWave", instanceName="init")
    s.instantiate()
    s.setupExperiment()
    s.enterInitializationMode()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s.setReal([vr["cylinder.rod"]], [0.06])             # thicker than the 50 mm bore
    expect_error(lambda: s.exitInitializationMode())
    s.setReal([vr["cylinder.rod"]], [0.03])             # corrected
    s.setReal([vr["cylinder.rod_a"]], [0.05])           # a rod through A as thick as the bore
    expect_error(lambda: s.exitInitializationMode())
    s.setReal([vr["cylinder.rod_a"]], [0.0])            # a differential cylinder: goes on
    expect_error(lambda: s.setReal([vr["load.inclination"]], [2.0]))   # beyond +-pi/2: refused
    s.setReal([vr["load.inclination"]], [1.5707963267948966])
    s.exitInitializationMode()
    s.doStep(0.0, 1e-3)
    s.terminate()
    s.freeInstance()


def test_wrong_guid_is_refused(md, unzipdir):
    from fmpy.fmi2 import FMU2Slave

    s = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=unzipdir,
                  modelIdentifier="HydroWave", instanceName="guid")
    with pytest.raises(Exception):
        s.instantiate()


def test_tunable_parameters_change_the_run(rig_factory):
    a = rig_factory(name="tuned")
    b = rig_factory(name="nominal")
    run_outputs(a, 200)
    run_outputs(b, 200)
    a.set("pto.damping", 20000.0)
    pa = run_outputs(a, 3000)
    pb = run_outputs(b, 3000)
    # A heavier damper needs more pressure difference for the same motion.
    dp = lambda r: np.max(np.abs(r[:, 3] - r[:, 2]))  # noqa: E731
    assert dp(pa) > 1.5 * dp(pb)


def test_debug_logging_categories(rig_factory):
    rig = rig_factory(name="log", params={"reference.kind": 1, "reference.step_size": 0.4, "initial.position": 0.0})
    expect_error(lambda: rig.slave.setDebugLogging(True, ["noSuchCategory"]))
    rig.slave.setDebugLogging(True, ["logEvents"])
    rig.messages.clear()
    run_outputs(rig, 3000)   # a 0.4 m step from mid-stroke drives the piston onto the end stop
    events = [m for _, cat, m in rig.messages if cat == "logEvents"]
    assert any("end stop" in m for m in events), rig.messages[:5]
    pos = run_outputs(rig, 1)[0][0]
    assert 0.25 <= pos < 0.25 + 1e-3


def test_declared_dependencies_hold(md, rig_factory):
    """The model structure says which outputs an input moves at once: set each input at a
    communication point and read the outputs again at the same instant. Only the outputs that
    declare the input change (pto_power with pto_force); command, reference and tracking_error,
    which say what the valve had over the step just ended, change with no input."""
    declared = {u.variable.name: {d.name for d in (u.dependencies or [])} for u in md.outputs}
    inputs = ["valve_command", "position_reference", "pto_force"]
    for mode, changes in [(0, {"valve_command": 3.0, "pto_force": 800.0}),
                          (1, {"position_reference": 0.05, "pto_force": 800.0})]:
        rig = rig_factory(params={"controller.mode": mode, "reference.kind": 0})
        for _ in range(20):
            rig.step(1e-3)
        outputs = list(declared)
        before = dict(zip(outputs, rig.get(outputs)))
        for name, value in changes.items():
            rig.set(name, value)
            after = dict(zip(outputs, rig.get(outputs)))
            moved = {o for o in outputs if after[o] != before[o]}
            allowed = {o for o in outputs if name in declared[o]}
            assert moved <= allowed, (mode, name, moved - allowed)
            before = after
    assert declared["pto_power"] & set(inputs) == {"pto_force"}
    assert all(not (declared[o] & set(inputs)) for o in declared if o != "pto_power")
