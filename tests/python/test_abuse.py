"""The shared library driven directly through ctypes, the way a careless importer might: every
fmi2 function with a state restriction (and every unsupported one) in every state it is not
allowed in, and accepted in every state it is, for both interfaces: co-simulation (Instantiated, InitializationMode, StepComplete,
StepFailed, Terminated) and model exchange (Instantiated, InitializationMode, EventMode,
ContinuousTimeMode, Terminated); null and huge arrays, unknown references,
NaN and infinite values, unphysical parameters, bad steps, a null logger, a solver failure.
Each refusal returns fmi2Error (fmi2Discard for the failed step), logs a message naming what was
wrong, and leaves the instance exactly as it was (its serialized state is unchanged)."""
import ctypes as C
import math
import pathlib
import re

import pytest

from conftest import n_states
from refusals import assert_accepted_where_allowed, assert_refused_where_not_allowed

OK, WARNING, DISCARD, ERROR = 0, 1, 2, 3
LOGGER = C.CFUNCTYPE(None, C.c_void_p, C.c_char_p, C.c_int, C.c_char_p, C.c_char_p, C.c_char_p)


class Callbacks(C.Structure):
    _fields_ = [("logger", C.c_void_p), ("allocateMemory", C.c_void_p), ("freeMemory", C.c_void_p),
                ("stepFinished", C.c_void_p), ("componentEnvironment", C.c_void_p)]


class Lib:
    def __init__(self, path):
        self.dll = C.CDLL(str(path))
        d = self.dll
        d.fmi2Instantiate.restype = C.c_void_p
        d.fmi2Instantiate.argtypes = [C.c_char_p, C.c_int, C.c_char_p, C.c_char_p, C.c_void_p, C.c_int, C.c_int]
        d.fmi2FreeInstance.argtypes = [C.c_void_p]
        d.fmi2FreeInstance.restype = None
        for name in ("fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset",
                     "fmi2CancelStep", "fmi2EnterEventMode", "fmi2EnterContinuousTimeMode"):
            getattr(d, name).argtypes = [C.c_void_p]
        d.fmi2SetupExperiment.argtypes = [C.c_void_p, C.c_int, C.c_double, C.c_double, C.c_int, C.c_double]
        d.fmi2DoStep.argtypes = [C.c_void_p, C.c_double, C.c_double, C.c_int]
        for name in ("fmi2GetReal", "fmi2SetReal"):
            getattr(d, name).argtypes = [C.c_void_p, C.c_void_p, C.c_size_t, C.c_void_p]
        for name in ("fmi2GetInteger", "fmi2SetInteger", "fmi2GetBoolean", "fmi2SetBoolean", "fmi2GetString",
                     "fmi2SetString"):
            getattr(d, name).argtypes = [C.c_void_p, C.c_void_p, C.c_size_t, C.c_void_p]
        d.fmi2SetDebugLogging.argtypes = [C.c_void_p, C.c_int, C.c_size_t, C.c_void_p]
        d.fmi2GetFMUstate.argtypes = [C.c_void_p, C.c_void_p]
        d.fmi2SetFMUstate.argtypes = [C.c_void_p, C.c_void_p]
        d.fmi2FreeFMUstate.argtypes = [C.c_void_p, C.c_void_p]
        d.fmi2SerializedFMUstateSize.argtypes = [C.c_void_p, C.c_void_p, C.c_void_p]
        d.fmi2SerializeFMUstate.argtypes = [C.c_void_p, C.c_void_p, C.c_void_p, C.c_size_t]
        d.fmi2GetStatus.argtypes = [C.c_void_p, C.c_int, C.c_void_p]
        d.fmi2GetRealStatus.argtypes = [C.c_void_p, C.c_int, C.c_void_p]
        d.fmi2GetDirectionalDerivative.argtypes = [C.c_void_p] + [C.c_void_p, C.c_size_t] * 2 + [C.c_void_p] * 2
        d.fmi2SetRealInputDerivatives.argtypes = [C.c_void_p, C.c_void_p, C.c_size_t, C.c_void_p, C.c_void_p]
        d.fmi2GetRealOutputDerivatives.argtypes = [C.c_void_p, C.c_void_p, C.c_size_t, C.c_void_p, C.c_void_p]
        for name in ("fmi2GetBooleanStatus", "fmi2GetIntegerStatus", "fmi2GetStringStatus"):
            getattr(d, name).argtypes = [C.c_void_p, C.c_int, C.c_void_p]
        d.fmi2NewDiscreteStates.argtypes = [C.c_void_p, C.c_void_p]
        d.fmi2SetTime.argtypes = [C.c_void_p, C.c_double]
        for name in ("fmi2GetDerivatives", "fmi2GetContinuousStates", "fmi2SetContinuousStates",
                     "fmi2GetEventIndicators", "fmi2GetNominalsOfContinuousStates"):
            getattr(d, name).argtypes = [C.c_void_p, C.c_void_p, C.c_size_t]
        d.fmi2CompletedIntegratorStep.argtypes = [C.c_void_p, C.c_int, C.c_void_p, C.c_void_p]


@pytest.fixture(scope="module")
def lib(unzipdir):
    return Lib(pathlib.Path(unzipdir) / "binaries" / "linux64" / "HydroWave.so")


class EventInfo(C.Structure):
    _fields_ = [("newDiscreteStatesNeeded", C.c_int), ("terminateSimulation", C.c_int),
                ("nominalsOfContinuousStatesChanged", C.c_int), ("valuesOfContinuousStatesChanged", C.c_int),
                ("nextEventTimeDefined", C.c_int), ("nextEventTime", C.c_double)]


CO_SIMULATION, MODEL_EXCHANGE = 1, 0


class Inst:
    def __init__(self, lib, md, logger=True, fmu_type=CO_SIMULATION):
        self.lib, self.d = lib, lib.dll
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.messages = []
        self._log = LOGGER(lambda env, name, status, cat, fmt, arg: self.messages.append(
            (status, (cat or b"").decode(), (arg if fmt == b"%s" else fmt or b"").decode())))
        self.cb = Callbacks(C.cast(self._log, C.c_void_p).value if logger else None, None, None, None, None)
        self.fmu_type = fmu_type
        self.c = self.d.fmi2Instantiate(b"abuse", fmu_type, md.guid.encode(), b"file:///tmp", C.byref(self.cb), 0, 0)
        assert self.c
        self.t = 0.0

    def free(self):
        self.d.fmi2FreeInstance(self.c)

    def reals(self, names, values=None):
        vrs = (C.c_uint * len(names))(*[self.vr[n] for n in names])
        buf = (C.c_double * len(names))(*(values or [0.0] * len(names)))
        if values is None:
            st = self.d.fmi2GetReal(self.c, vrs, len(names), buf)
            return st, list(buf)
        return self.d.fmi2SetReal(self.c, vrs, len(names), buf), None

    def snapshot(self):
        s = C.c_void_p()
        assert self.d.fmi2GetFMUstate(self.c, C.byref(s)) == OK
        n = C.c_size_t()
        assert self.d.fmi2SerializedFMUstateSize(self.c, s, C.byref(n)) == OK
        buf = (C.c_char * n.value)()
        assert self.d.fmi2SerializeFMUstate(self.c, s, buf, n.value) == OK
        assert self.d.fmi2FreeFMUstate(self.c, C.byref(s)) == OK
        return bytes(buf)

    def to(self, phase, stop=None):
        d = self.d
        if phase == "Instantiated":
            return self
        if phase == "StepFailed":
            # A spool at 10 krad/s, nearly undamped, at tolerance 1e-13: the step exceeds its
            # work bound and is discarded, which leaves the instance in StepFailed.
            assert d.fmi2SetupExperiment(self.c, 1, 1e-13, 0.0, 0, 0.0) == OK
            assert d.fmi2EnterInitializationMode(self.c) == OK
            for n, v in [("valve.omega_n", 1e4), ("valve.zeta", 0.01), ("load.mass", 0.01), ("controller.kp", 1e6)]:
                assert self.reals([n], [v])[0] == OK
            assert d.fmi2ExitInitializationMode(self.c) == OK
            assert d.fmi2DoStep(self.c, 0.0, 1e-3, 1) == OK
            assert d.fmi2DoStep(self.c, 1e-3, 0.05, 1) == DISCARD
            self.t = 1e-3
            return self
        assert d.fmi2SetupExperiment(self.c, 0, 0.0, 0.0, stop is not None, stop or 0.0) == OK
        assert d.fmi2EnterInitializationMode(self.c) == OK
        if phase == "InitializationMode":
            return self
        assert d.fmi2ExitInitializationMode(self.c) == OK
        if self.fmu_type == MODEL_EXCHANGE:
            return self.to_exchange_phase(phase)
        assert d.fmi2DoStep(self.c, 0.0, 1e-3, 1) == OK
        self.t = 1e-3
        if phase == "StepComplete":
            return self
        assert d.fmi2Terminate(self.c) == OK
        return self


    def to_exchange_phase(self, phase):
        d = self.d
        info = EventInfo()
        assert d.fmi2NewDiscreteStates(self.c, C.byref(info)) == OK
        if phase == "EventMode":
            return self
        assert d.fmi2EnterContinuousTimeMode(self.c) == OK
        if phase == "ContinuousTimeMode":
            return self
        assert d.fmi2Terminate(self.c) == OK
        return self


PHASES = ["Instantiated", "InitializationMode", "StepComplete", "StepFailed", "Terminated"]
EXCHANGE_PHASES = ["Instantiated", "InitializationMode", "EventMode", "ContinuousTimeMode", "Terminated"]


def calls(inst):
    """Each call with valid arguments, and the phases the standard allows it in (FMI 2.0,
    section 4.2.4, co-simulation state machine)."""
    d, c = inst.d, inst.c
    vr = (C.c_uint * 1)(inst.vr["position"])
    par = (C.c_uint * 1)(inst.vr["pto.damping"])
    val = (C.c_double * 1)(1234.0)
    ival = (C.c_int * 1)(0)
    out = C.c_int()
    real = C.c_double()
    text = C.c_char_p()
    get_phases = {"InitializationMode", "StepComplete", "StepFailed", "Terminated"}
    set_phases = {"Instantiated", "InitializationMode", "StepComplete"}
    status_phases = {"StepComplete", "StepFailed", "Terminated"}
    ivr = (C.c_uint * 1)(inst.vr["controller.mode"])
    return [
        ("fmi2SetupExperiment", lambda: d.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), {"Instantiated"}),
        ("fmi2EnterInitializationMode", lambda: d.fmi2EnterInitializationMode(c), {"Instantiated"}),
        ("fmi2ExitInitializationMode", lambda: d.fmi2ExitInitializationMode(c), {"InitializationMode"}),
        ("fmi2Terminate", lambda: d.fmi2Terminate(c), {"StepComplete", "StepFailed"}),
        ("fmi2DoStep", lambda: d.fmi2DoStep(c, inst.t, 1e-3, 1), {"StepComplete"}),
        ("fmi2GetReal", lambda: d.fmi2GetReal(c, vr, 1, val), get_phases),
        ("fmi2GetInteger", lambda: d.fmi2GetInteger(c, ivr, 1, ival), get_phases),
        ("fmi2GetBoolean", lambda: d.fmi2GetBoolean(c, None, 0, ival), get_phases),
        ("fmi2GetString", lambda: d.fmi2GetString(c, None, 0, C.byref(text)), get_phases),
        ("fmi2SetReal", lambda: d.fmi2SetReal(c, par, 1, val), set_phases),
        ("fmi2SetInteger", lambda: d.fmi2SetInteger(c, None, 0, ival), set_phases),
        ("fmi2SetBoolean", lambda: d.fmi2SetBoolean(c, None, 0, ival), set_phases),
        ("fmi2SetString", lambda: d.fmi2SetString(c, None, 0, C.byref(text)), set_phases),
        ("fmi2GetStatus", lambda: d.fmi2GetStatus(c, 0, C.byref(out)), status_phases),
        ("fmi2GetRealStatus", lambda: d.fmi2GetRealStatus(c, 2, C.byref(real)), status_phases),
        ("fmi2GetBooleanStatus", lambda: d.fmi2GetBooleanStatus(c, 3, C.byref(out)), status_phases),
        ("fmi2GetIntegerStatus", lambda: d.fmi2GetIntegerStatus(c, 0, C.byref(out)), set()),
        ("fmi2GetStringStatus", lambda: d.fmi2GetStringStatus(c, 0, C.byref(text)), set()),
        ("fmi2CancelStep", lambda: d.fmi2CancelStep(c), set()),
        ("fmi2GetDirectionalDerivative", lambda: d.fmi2GetDirectionalDerivative(c, vr, 1, par, 1, val, val), set()),
        ("fmi2SetRealInputDerivatives", lambda: d.fmi2SetRealInputDerivatives(c, vr, 1, ival, val), set()),
        ("fmi2GetRealOutputDerivatives", lambda: d.fmi2GetRealOutputDerivatives(c, vr, 1, ival, val), set()),
        ("fmi2EnterEventMode", lambda: d.fmi2EnterEventMode(c), set()),
        ("fmi2EnterContinuousTimeMode", lambda: d.fmi2EnterContinuousTimeMode(c), set()),
        ("fmi2NewDiscreteStates", lambda: d.fmi2NewDiscreteStates(c, None), set()),
        ("fmi2SetTime", lambda: d.fmi2SetTime(c, C.c_double(0.0)), set()),
        ("fmi2GetDerivatives", lambda: d.fmi2GetDerivatives(c, val, 1), set()),
        ("fmi2GetContinuousStates", lambda: d.fmi2GetContinuousStates(c, val, 1), set()),
        ("fmi2SetContinuousStates", lambda: d.fmi2SetContinuousStates(c, val, 1), set()),
        ("fmi2GetEventIndicators", lambda: d.fmi2GetEventIndicators(c, val, 0), set()),
        ("fmi2GetNominalsOfContinuousStates", lambda: d.fmi2GetNominalsOfContinuousStates(c, val, 1), set()),
        ("fmi2CompletedIntegratorStep", lambda: d.fmi2CompletedIntegratorStep(c, 1, C.byref(out), C.byref(out)), set()),
    ]


def exchange_calls(inst):
    """Each call with valid arguments, and the phases the standard allows it in for model exchange
    (FMI 2.0, section 3.2.3); co-simulation's own functions are allowed in none."""
    d, c = inst.d, inst.c
    pos = (C.c_uint * 1)(inst.vr["position"])
    state = (C.c_uint * 1)(inst.vr["position"])
    der = (C.c_uint * 1)(inst.vr["der(position)"])
    inp = (C.c_uint * 1)(inst.vr["pto_force"])
    val = (C.c_double * 1)(12.0)
    nx = n_states()
    x = (C.c_double * nx)()
    ival = (C.c_int * 1)(0)
    out = C.c_int()
    text = C.c_char_p()
    info = EventInfo()
    get = {"InitializationMode", "EventMode", "ContinuousTimeMode", "Terminated"}
    running = {"EventMode", "ContinuousTimeMode"}
    discrete_set = {"Instantiated", "InitializationMode", "EventMode"}
    cs_only = {n for n, _, _ in calls(inst)} - {n for n in ME_SHARED}
    rows = [
        ("fmi2SetupExperiment", lambda: d.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), {"Instantiated"}),
        ("fmi2EnterInitializationMode", lambda: d.fmi2EnterInitializationMode(c), {"Instantiated"}),
        ("fmi2ExitInitializationMode", lambda: d.fmi2ExitInitializationMode(c), {"InitializationMode"}),
        ("fmi2Terminate", lambda: d.fmi2Terminate(c), running),
        ("fmi2GetReal", lambda: d.fmi2GetReal(c, pos, 1, val), get),
        ("fmi2GetInteger", lambda: d.fmi2GetInteger(c, None, 0, ival), get),
        ("fmi2GetBoolean", lambda: d.fmi2GetBoolean(c, None, 0, ival), get),
        ("fmi2GetString", lambda: d.fmi2GetString(c, None, 0, C.byref(text)), get),
        ("fmi2SetReal", lambda: d.fmi2SetReal(c, inp, 1, val), discrete_set | {"ContinuousTimeMode"}),
        ("fmi2SetInteger", lambda: d.fmi2SetInteger(c, None, 0, ival), discrete_set),
        ("fmi2SetBoolean", lambda: d.fmi2SetBoolean(c, None, 0, ival), discrete_set),
        ("fmi2SetString", lambda: d.fmi2SetString(c, None, 0, C.byref(text)), discrete_set),
        ("fmi2GetDirectionalDerivative", lambda: d.fmi2GetDirectionalDerivative(c, der, 1, state, 1, val, val), get),
        ("fmi2EnterEventMode", lambda: d.fmi2EnterEventMode(c), running),
        ("fmi2NewDiscreteStates", lambda: d.fmi2NewDiscreteStates(c, C.byref(info)), {"EventMode"}),
        ("fmi2EnterContinuousTimeMode", lambda: d.fmi2EnterContinuousTimeMode(c), {"EventMode"}),
        ("fmi2CompletedIntegratorStep", lambda: d.fmi2CompletedIntegratorStep(c, 1, C.byref(out), C.byref(out)),
         {"ContinuousTimeMode"}),
        ("fmi2SetTime", lambda: d.fmi2SetTime(c, C.c_double(0.0)), running),
        ("fmi2SetContinuousStates", lambda: d.fmi2SetContinuousStates(c, x, nx), {"ContinuousTimeMode"}),
        ("fmi2GetDerivatives", lambda: d.fmi2GetDerivatives(c, x, nx), get),
        ("fmi2GetEventIndicators", lambda: d.fmi2GetEventIndicators(c, None, 0), get),
        ("fmi2GetContinuousStates", lambda: d.fmi2GetContinuousStates(c, x, nx), get),
        ("fmi2GetNominalsOfContinuousStates", lambda: d.fmi2GetNominalsOfContinuousStates(c, x, nx),
         get | {"Instantiated"}),
    ]
    return rows + [(n, f, set()) for n, f, _ in calls(inst) if n in cs_only]


# The functions both interfaces have (their model-exchange rows are above).
ME_SHARED = {"fmi2SetupExperiment", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate",
             "fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger",
             "fmi2SetBoolean", "fmi2SetString", "fmi2GetDirectionalDerivative", "fmi2EnterEventMode",
             "fmi2EnterContinuousTimeMode", "fmi2NewDiscreteStates", "fmi2SetTime", "fmi2GetDerivatives",
             "fmi2GetContinuousStates", "fmi2SetContinuousStates", "fmi2GetEventIndicators",
             "fmi2GetNominalsOfContinuousStates", "fmi2CompletedIntegratorStep"}


CASES = [(CO_SIMULATION, p) for p in PHASES] + [(MODEL_EXCHANGE, p) for p in EXCHANGE_PHASES]


@pytest.mark.parametrize("fmu_type,phase", CASES, ids=[("cs-" if t else "me-") + p for t, p in CASES])
def test_every_function_in_every_state_it_is_not_allowed_in(lib, md, fmu_type, phase):
    table = calls if fmu_type == CO_SIMULATION else exchange_calls
    assert_refused_where_not_allowed(lambda: Inst(lib, md, fmu_type=fmu_type).to(phase), table, phase,
                                     ("cs " if fmu_type == CO_SIMULATION else "me ") + phase)


@pytest.mark.parametrize("fmu_type,phase", CASES, ids=[("cs-" if t else "me-") + p for t, p in CASES])
def test_every_function_is_accepted_in_every_state_it_is_allowed_in(lib, md, fmu_type, phase):
    table = calls if fmu_type == CO_SIMULATION else exchange_calls
    assert_accepted_where_allowed(lambda: Inst(lib, md, fmu_type=fmu_type).to(phase), table, phase,
                                  ("cs " if fmu_type == CO_SIMULATION else "me ") + phase)


def test_null_and_huge_arrays_and_unknown_references(lib, md):
    inst = Inst(lib, md).to("StepComplete")
    d, c = inst.d, inst.c
    before = inst.snapshot()
    buf = (C.c_double * 4)()
    vr = (C.c_uint * 1)(inst.vr["position"])
    assert d.fmi2GetReal(c, None, 1, buf) == ERROR
    assert d.fmi2GetReal(c, vr, 1, None) == ERROR
    assert d.fmi2GetReal(c, vr, 2**62, buf) == ERROR
    assert d.fmi2GetReal(c, None, 0, None) == OK
    assert d.fmi2SetReal(c, (C.c_uint * 1)(424242), 1, buf) == ERROR
    assert "424242" in inst.messages[-1][2]
    assert d.fmi2GetInteger(c, vr, 1, (C.c_int * 1)()) == ERROR   # a Real, not an Integer
    assert d.fmi2GetBoolean(c, vr, 1, (C.c_int * 1)()) == ERROR
    assert d.fmi2GetString(c, None, 0, None) == OK
    assert d.fmi2SetDebugLogging(c, 1, 1, (C.c_char_p * 1)(None)) == ERROR
    assert d.fmi2GetFMUstate(c, None) == ERROR
    assert d.fmi2SetFMUstate(c, None) == ERROR
    assert inst.snapshot() == before
    inst.free()


def mentions(msg, value):
    """Whether the message states the refused value (numbers parsed, so 1.2e9 = 1200000000)."""
    if math.isnan(value):
        return "NaN" in msg
    if math.isinf(value):
        return "inf" in msg
    numbers = re.findall(r"[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?", msg)
    return any(float(n) == value for n in numbers)


@pytest.mark.parametrize("name,value", [
    ("valve_command", math.nan), ("pto_force", math.inf), ("position_reference", -math.inf),
    ("load.mass", 0.0), ("load.mass", -25.0), ("cylinder.dead_volume", 0.0), ("cylinder.dead_volume", -1e-4),
    ("fluid.bulk_modulus", 0.0), ("fluid.bulk_modulus", -1.2e9), ("fluid.density", math.nan),
    ("pto.damping", math.inf), ("valve.omega_n", -535.0),
])
def test_nan_infinite_and_unphysical_values_are_refused_by_name(lib, md, name, value):
    for phase in ("Instantiated", "InitializationMode", "StepComplete"):
        inst = Inst(lib, md).to(phase)
        if phase == "StepComplete" and "." in name and name != "pto.damping":
            inst.free()
            continue
        before = inst.snapshot()
        inst.messages.clear()
        assert inst.reals([name], [value])[0] == ERROR
        msg = inst.messages[-1][2]
        assert name in msg and mentions(msg, value), msg
        assert inst.snapshot() == before
        inst.free()


def test_bad_steps(lib, md):
    inst = Inst(lib, md).to("StepComplete", stop=0.01)
    d, c = inst.d, inst.c
    before = inst.snapshot()
    for t, h in [(inst.t, 0.0), (inst.t, -1e-3), (inst.t, math.nan), (inst.t + 0.5, 1e-3), (math.inf, 1e-3),
                 (inst.t, 1.0)]:          # the last one goes past stopTime
        inst.messages.clear()
        assert d.fmi2DoStep(c, t, h, 1) == ERROR, (t, h)
        assert "fmi2DoStep" in inst.messages[-1][2]
    assert inst.snapshot() == before
    assert d.fmi2DoStep(c, inst.t, 1e-3, 1) == OK     # still usable
    inst.free()


def test_a_null_logger_is_never_called(lib, md):
    inst = Inst(lib, md, logger=False).to("StepComplete")
    d, c = inst.d, inst.c
    assert d.fmi2DoStep(c, 99.0, 1e-3, 1) == ERROR
    assert inst.reals(["load.mass"], [-1.0])[0] == ERROR
    assert d.fmi2GetReal(c, None, 3, None) == ERROR
    assert d.fmi2DoStep(c, inst.t, 1e-3, 1) == OK
    d.fmi2FreeInstance(None)      # freeing a null component is allowed
    inst.free()


def test_solver_failure_discards_the_step_and_reports_the_last_good_time(lib, md):
    """A spool at 10 krad/s, almost undamped, a 10 g load and a gain of 1e6 V/m at tolerance 1e-13:
    the integrator cannot meet the tolerance within its work bound, so the step is refused."""
    inst = Inst(lib, md)
    d, c = inst.d, inst.c
    assert d.fmi2SetupExperiment(c, 1, 1e-13, 0.0, 0, 0.0) == OK
    assert d.fmi2EnterInitializationMode(c) == OK
    for n, v in [("valve.omega_n", 1e4), ("valve.zeta", 0.01), ("load.mass", 0.01), ("controller.kp", 1e6)]:
        assert inst.reals([n], [v])[0] == OK
    assert d.fmi2ExitInitializationMode(c) == OK
    assert d.fmi2DoStep(c, 0.0, 1e-3, 1) == OK
    inst.messages.clear()
    status = d.fmi2DoStep(c, 1e-3, 1.0, 1)
    assert status == DISCARD
    assert "work bound" in inst.messages[-1][2]
    last = C.c_double()
    assert d.fmi2GetRealStatus(c, 2, C.byref(last)) == OK
    assert last.value == pytest.approx(1e-3)
    st = C.c_int()
    assert d.fmi2GetStatus(c, 0, C.byref(st)) == OK and st.value == DISCARD
    assert d.fmi2DoStep(c, 1e-3, 1e-3, 1) == ERROR    # StepFailed: only terminate, reset or a state
    assert d.fmi2Terminate(c) == OK
    assert d.fmi2Reset(c) == OK
    inst.free()


def test_an_input_the_mode_ignores_is_warned_about_once(lib, md):
    """The default mode is closed loop: a valve command does nothing there, and the FMU says so
    once, naming the input, its value and how to switch to open loop."""
    inst = Inst(lib, md).to("StepComplete")
    for _ in range(3):
        assert inst.reals(["valve_command"], [5.0])[0] == OK
        assert inst.d.fmi2DoStep(inst.c, inst.t, 1e-3, 1) == OK
        inst.t += 1e-3
    warned = [m for m in inst.messages if "is ignored" in m[2]]
    assert len(warned) == 1, inst.messages
    assert warned[0][0] == WARNING and "valve_command = 5" in warned[0][2] and "controller.mode = 0" in warned[0][2]
    assert abs(inst.reals(["position"])[1][0]) < 1e-9  # the rod stays put
    inst.free()
    # Open loop: the same command moves the rod, and nothing is said.
    inst = Inst(lib, md)
    mode = (C.c_uint * 1)(inst.vr["controller.mode"])
    assert inst.d.fmi2SetInteger(inst.c, mode, 1, (C.c_int * 1)(0)) == OK
    inst.to("StepComplete")
    assert inst.reals(["valve_command"], [5.0])[0] == OK
    for _ in range(50):
        assert inst.d.fmi2DoStep(inst.c, inst.t, 1e-3, 1) == OK
        inst.t += 1e-3
    assert inst.reals(["position"])[1][0] > 1e-4
    assert not [m for m in inst.messages if "is ignored" in m[2]]
    inst.free()
