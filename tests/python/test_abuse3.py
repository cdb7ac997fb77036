"""The FMI 3.0 library driven through ctypes, by a table written here from the standard's text
(section 3.2, the common states; 3.3.1 Continuous-Time Mode; 4.3.1 Step Mode), independent of the
FMU's own (src/fmi/calls.rs). Both sides, in every state of co-simulation (Instantiated,
InitializationMode, StepComplete = Step Mode, Terminated) and model exchange (Instantiated,
InitializationMode, EventMode, ContinuousTimeMode, Terminated): every call the standard allows in
a state is accepted there, every getter among them; every call it does not allow, and every
function of a feature the FMU does not offer, returns fmi3Error, logs a message that names the
function, and leaves the instance as it was (its serialized state is unchanged)."""
import ctypes as C
import os
import pathlib

import pytest
from fmpy import extract, read_model_description

from conftest import ROOT, n_states
from refusals import assert_accepted_where_allowed, assert_refused_where_not_allowed

OK, DISCARD, ERROR = 0, 2, 3
LOG = C.CFUNCTYPE(None, C.c_void_p, C.c_int, C.c_char_p, C.c_char_p)
P, S, B, D = C.c_void_p, C.c_size_t, C.c_bool, C.c_double


@pytest.fixture(scope="module")
def fmu3(tmp_path_factory):
    path = pathlib.Path(os.environ.get("HYDROWAVE_FMU3", ROOT / "target" / "fmu" / "HydroWave3.fmu"))
    unzip = extract(str(path), unzipdir=str(tmp_path_factory.mktemp("fmu3")))
    md = read_model_description(str(path))
    dll = C.CDLL(str(pathlib.Path(unzip) / "binaries" / "x86_64-linux" / "HydroWave.so"))
    dll.fmi3InstantiateCoSimulation.restype = P
    dll.fmi3InstantiateCoSimulation.argtypes = [C.c_char_p, C.c_char_p, C.c_char_p, B, B, B, B, P, S, P, LOG, P]
    dll.fmi3InstantiateModelExchange.restype = P
    dll.fmi3InstantiateModelExchange.argtypes = [C.c_char_p, C.c_char_p, C.c_char_p, B, B, P, LOG]
    dll.fmi3FreeInstance.argtypes = [P]
    dll.fmi3FreeInstance.restype = None
    dll.fmi3EnterInitializationMode.argtypes = [P, B, D, D, B, D]
    dll.fmi3DoStep.argtypes = [P, D, D, B, P, P, P, P]
    dll.fmi3SetTime.argtypes = [P, D]
    dll.fmi3CompletedIntegratorStep.argtypes = [P, B, P, P]
    return md, dll


class Inst:
    def __init__(self, fmu3, kind):
        md, self.d = fmu3
        self.kind = kind
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.messages = []
        self._log = LOG(lambda env, status, cat, msg: self.messages.append((status, msg.decode())))
        token = md.instantiationToken.encode()
        if kind == "cs":
            self.c = self.d.fmi3InstantiateCoSimulation(b"a", token, None, False, False, False, False, None, 0,
                                                        None, self._log, None)
        else:
            self.c = self.d.fmi3InstantiateModelExchange(b"a", token, None, False, False, None, self._log)
        assert self.c

    def free(self):
        self.d.fmi3FreeInstance(self.c)

    def set_f64(self, name, value):
        vr = (C.c_uint32 * 1)(self.vr[name])
        return self.d.fmi3SetFloat64(C.c_void_p(self.c), vr, C.c_size_t(1), (C.c_double * 1)(value), C.c_size_t(1))

    def step(self, t, h):
        flags = [C.c_bool() for _ in range(3)]
        last = C.c_double()
        return self.d.fmi3DoStep(self.c, t, h, True, *[C.byref(f) for f in flags], C.byref(last))

    def snapshot(self):
        s, n = C.c_void_p(), C.c_size_t()
        c = C.c_void_p(self.c)
        assert self.d.fmi3GetFMUState(c, C.byref(s)) == OK
        assert self.d.fmi3SerializedFMUStateSize(c, s, C.byref(n)) == OK
        buf = (C.c_uint8 * n.value)()
        assert self.d.fmi3SerializeFMUState(c, s, buf, n) == OK
        assert self.d.fmi3FreeFMUState(c, C.byref(s)) == OK
        return bytes(buf)

    def to(self, phase):
        d = self.d
        if phase == "Instantiated":
            return self
        assert d.fmi3EnterInitializationMode(self.c, False, 0.0, 0.0, False, 0.0) == OK
        if phase == "InitializationMode":
            return self
        assert d.fmi3ExitInitializationMode(C.c_void_p(self.c)) == OK
        if self.kind == "cs":
            assert self.step(0.0, 1e-3) == OK
            if phase == "Terminated":
                assert d.fmi3Terminate(C.c_void_p(self.c)) == OK
            return self
        flags = [C.c_bool() for _ in range(5)]
        nxt = C.c_double()
        assert d.fmi3UpdateDiscreteStates(C.c_void_p(self.c), *[C.byref(f) for f in flags], C.byref(nxt)) == OK
        if phase == "EventMode":
            return self
        assert d.fmi3EnterContinuousTimeMode(C.c_void_p(self.c)) == OK
        if phase == "Terminated":
            assert d.fmi3Terminate(C.c_void_p(self.c)) == OK
        return self


# The standard's state names for the states of this FMU, by interface.
CS_STATES = {"Instantiated", "InitializationMode", "StepComplete", "Terminated"}
ME_STATES = {"Instantiated", "InitializationMode", "EventMode", "ContinuousTimeMode", "Terminated"}
# fmi3Get{VariableType}: Instantiated (start values), Initialization Mode, Event, Continuous-Time and
# Step Mode, Terminated. fmi3Set{VariableType}: Instantiated, Initialization, Event and Step Mode;
# in Continuous-Time Mode only continuous (floating-point) inputs and states; never in Terminated.
GET = CS_STATES | ME_STATES
SET = {"Instantiated", "InitializationMode", "EventMode", "StepComplete"}
SET_CONTINUOUS = SET | {"ContinuousTimeMode"}
# What model exchange computes from Initialization Mode on, and in Terminated.
EVALUATED = {"InitializationMode", "EventMode", "ContinuousTimeMode", "Terminated"}
NO_VARIABLE_TYPES = ["Float32", "Int8", "UInt8", "Int16", "UInt16", "UInt32", "Int64", "UInt64", "Boolean",
                     "String"]


def variable_calls(inst):
    """Every fmi3Get and fmi3Set: the types with variables on one, the others on none."""
    d, c = inst.d, C.c_void_p(inst.c)
    time, pos = (C.c_uint32 * 1)(0), (C.c_uint32 * 1)(inst.vr["position"])
    inp = (C.c_uint32 * 1)(inst.vr["pto_force"])
    mode = (C.c_uint32 * 1)(inst.vr["controller.mode"])
    val, ival = (C.c_double * 1)(12.0), (C.c_int32 * 1)(1)
    one, zero = C.c_size_t(1), C.c_size_t(0)
    rows = [
        ("fmi3GetFloat64", lambda: d.fmi3GetFloat64(c, pos, one, val, one), GET),
        ("fmi3GetFloat64", lambda: d.fmi3GetFloat64(c, time, one, val, one), GET),
        ("fmi3GetInt32", lambda: d.fmi3GetInt32(c, mode, one, ival, one), GET),
        ("fmi3GetBinary", lambda: d.fmi3GetBinary(c, None, zero, None, None, zero), GET),
        ("fmi3SetFloat64", lambda: d.fmi3SetFloat64(c, inp, one, val, one), SET_CONTINUOUS),
        ("fmi3SetInt32", lambda: d.fmi3SetInt32(c, None, zero, None, zero), SET),
        ("fmi3SetBinary", lambda: d.fmi3SetBinary(c, None, zero, None, None, zero), SET),
    ]
    for t in NO_VARIABLE_TYPES:
        get, set_ = getattr(d, f"fmi3Get{t}"), getattr(d, f"fmi3Set{t}")
        rows.append((f"fmi3Get{t}", lambda g=get: g(c, None, zero, None, zero), GET))
        rows.append((f"fmi3Set{t}", lambda f=set_: f(c, None, zero, None, zero),
                     SET_CONTINUOUS if t == "Float32" else SET))
    return rows


def calls(inst):
    """(function, call, the states the FMI 3.0 standard allows it in for this interface)."""
    d, c = inst.d, C.c_void_p(inst.c)
    pos = (C.c_uint32 * 1)(inst.vr["position"])
    der = (C.c_uint32 * 1)(inst.vr["der(position)"])
    nx = n_states()
    # Valid values for every state (the eighth, a counterbalance line's pressure, at 50 bar; the
    # ninth, the friction's bristle deflection, at 0).
    val, x = (C.c_double * 1)(12.0), (C.c_double * nx)(0.0, 0.0, 0.0, 0.0, 5e6, 5e6, 1e7, 5e6)
    one, n_x, zero = C.c_size_t(1), C.c_size_t(nx), C.c_size_t(0)
    b = [C.c_bool() for _ in range(5)]
    t, n = C.c_double(), C.c_size_t()
    me = inst.kind == "me"
    states = ME_STATES if me else CS_STATES
    rows = [(name, f, allowed & states) for name, f, allowed in variable_calls(inst)] + [
        ("fmi3EnterInitializationMode", lambda: d.fmi3EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0),
         {"Instantiated"}),
        ("fmi3ExitInitializationMode", lambda: d.fmi3ExitInitializationMode(c), {"InitializationMode"}),
        ("fmi3Terminate", lambda: d.fmi3Terminate(c),
         {"EventMode", "ContinuousTimeMode"} if me else {"StepComplete"}),
        ("fmi3DoStep", lambda: inst.step(1e-3, 1e-3), set() if me else {"StepComplete"}),
        # Features not offered: co-simulation without event mode, no clocks, no configuration, no
        # adjoints, output derivatives or per-element dependencies.
        ("fmi3EnterStepMode", lambda: d.fmi3EnterStepMode(c), set()),
        ("fmi3EvaluateDiscreteStates", lambda: d.fmi3EvaluateDiscreteStates(c), set()),
        ("fmi3EnterConfigurationMode", lambda: d.fmi3EnterConfigurationMode(c), set()),
        ("fmi3GetClock", lambda: d.fmi3GetClock(c, pos, one, None), set()),
        ("fmi3GetAdjointDerivative", lambda: d.fmi3GetAdjointDerivative(c, der, one, pos, one, val, one, val, one),
         set()),
        ("fmi3EnterEventMode", lambda: d.fmi3EnterEventMode(c), {"ContinuousTimeMode"} if me else set()),
    ]
    me_rows = [
        ("fmi3GetDirectionalDerivative",
         lambda: d.fmi3GetDirectionalDerivative(c, der, one, pos, one, val, one, val, one), EVALUATED),
        ("fmi3UpdateDiscreteStates", lambda: d.fmi3UpdateDiscreteStates(c, *[C.byref(f) for f in b], C.byref(t)),
         {"EventMode"}),
        ("fmi3EnterContinuousTimeMode", lambda: d.fmi3EnterContinuousTimeMode(c), {"EventMode"}),
        ("fmi3CompletedIntegratorStep", lambda: d.fmi3CompletedIntegratorStep(c, True, C.byref(b[0]), C.byref(b[1])),
         {"ContinuousTimeMode"}),
        ("fmi3SetTime", lambda: d.fmi3SetTime(c, 0.0), {"ContinuousTimeMode"}),
        ("fmi3SetContinuousStates", lambda: d.fmi3SetContinuousStates(c, x, n_x), {"ContinuousTimeMode"}),
        ("fmi3GetContinuousStateDerivatives", lambda: d.fmi3GetContinuousStateDerivatives(c, x, n_x), EVALUATED),
        ("fmi3GetContinuousStates", lambda: d.fmi3GetContinuousStates(c, x, n_x), EVALUATED),
        ("fmi3GetEventIndicators", lambda: d.fmi3GetEventIndicators(c, None, zero), EVALUATED),
        ("fmi3GetNominalsOfContinuousStates", lambda: d.fmi3GetNominalsOfContinuousStates(c, x, n_x), EVALUATED),
        ("fmi3GetNumberOfContinuousStates", lambda: d.fmi3GetNumberOfContinuousStates(c, C.byref(n)),
         {"Instantiated", "EventMode"}),
        ("fmi3GetNumberOfEventIndicators", lambda: d.fmi3GetNumberOfEventIndicators(c, C.byref(n)),
         {"Instantiated", "EventMode"}),
    ]
    return rows + [(name, f, allowed if me else set()) for name, f, allowed in me_rows]


CASES = [("cs", p) for p in sorted(CS_STATES)] + [("me", p) for p in sorted(ME_STATES)]


@pytest.mark.parametrize("kind,phase", CASES, ids=[f"{k}-{p}" for k, p in CASES])
def test_every_fmi3_function_in_every_state_it_is_not_allowed_in(fmu3, kind, phase):
    assert_refused_where_not_allowed(lambda: Inst(fmu3, kind).to(phase), calls, phase, f"{kind} {phase}")


@pytest.mark.parametrize("kind,phase", CASES, ids=[f"{k}-{p}" for k, p in CASES])
def test_every_fmi3_function_is_accepted_in_every_state_it_is_allowed_in(fmu3, kind, phase):
    assert_accepted_where_allowed(lambda: Inst(fmu3, kind).to(phase), calls, phase, f"{kind} {phase}")


def test_time_reads_through_get_float64_in_every_state_and_cannot_be_set(fmu3):
    """Value reference 0 is the independent variable: fmusim and OMSimulator read it."""
    for kind, states in (("cs", CS_STATES), ("me", ME_STATES)):
        for phase in sorted(states):
            inst = Inst(fmu3, kind).to(phase)
            t = (C.c_double * 1)()
            vr = (C.c_uint32 * 1)(0)
            assert inst.d.fmi3GetFloat64(C.c_void_p(inst.c), vr, C.c_size_t(1), t, C.c_size_t(1)) == OK
            want = 1e-3 if kind == "cs" and phase in ("StepComplete", "Terminated") else 0.0
            assert t[0] == want, (kind, phase, t[0])
            if phase != "Terminated":
                inst.messages.clear()
                assert inst.d.fmi3SetFloat64(C.c_void_p(inst.c), vr, C.c_size_t(1), t, C.c_size_t(1)) == ERROR
                assert "independent variable" in inst.messages[-1][-1]
            inst.free()


def test_a_discarded_step_leaves_step_mode_as_it_was(fmu3):
    """FMI 3.0 has no StepFailed state: a discarded fmi3DoStep leaves the FMU in Step Mode as it
    was before the call, so the importer may retry with a shorter step."""
    inst = Inst(fmu3, "cs")
    d = inst.d
    assert d.fmi3EnterInitializationMode(inst.c, True, 1e-13, 0.0, False, 0.0) == OK
    # As in the 2.0 suite: a stiff spool at tolerance 1e-13 exceeds the step's work bound.
    for n, v in [("valve.omega_n", 1e4), ("valve.zeta", 0.01), ("load.mass", 0.01), ("controller.kp", 1e6)]:
        assert inst.set_f64(n, v) == OK
    assert d.fmi3ExitInitializationMode(C.c_void_p(inst.c)) == OK
    assert inst.step(0.0, 1e-3) == OK
    before = inst.snapshot()
    assert inst.step(1e-3, 0.05) == DISCARD
    assert inst.snapshot() == before
    assert inst.step(1e-3, 1e-3) == OK
    inst.free()


def test_a_bad_token_or_event_mode_is_refused_at_instantiation(fmu3):
    md, d = fmu3
    seen = []
    log = LOG(lambda env, status, cat, msg: seen.append(msg.decode()))
    assert not d.fmi3InstantiateModelExchange(b"a", b"{wrong}", None, False, False, None, log)
    assert "instantiationToken" in seen[-1]
    token = md.instantiationToken.encode()
    assert not d.fmi3InstantiateCoSimulation(b"a", token, None, False, False, True, False, None, 0, None, log, None)
    assert "eventModeUsed" in seen[-1]


def test_log_calls_says_ok_only_for_a_call_that_returned_ok(fmu3):
    inst = Inst(fmu3, "cs")
    d, c = inst.d, C.c_void_p(inst.c)
    cats = (C.c_char_p * 1)(b"logCalls")
    assert d.fmi3SetDebugLogging(c, True, C.c_size_t(1), cats) == OK
    val = (C.c_double * 1)()
    inst.messages.clear()
    assert d.fmi3GetFloat64(c, (C.c_uint32 * 1)(999), C.c_size_t(1), val, C.c_size_t(1)) == ERROR
    calls_logged = [(s, m) for s, m in inst.messages if m == "fmi3GetFloat64"]
    assert calls_logged == [(ERROR, "fmi3GetFloat64")], inst.messages
    inst.messages.clear()
    assert d.fmi3GetFloat64(c, (C.c_uint32 * 1)(inst.vr["position"]), C.c_size_t(1), val, C.c_size_t(1)) == OK
    assert inst.messages == [(OK, "fmi3GetFloat64")], inst.messages
    inst.free()
