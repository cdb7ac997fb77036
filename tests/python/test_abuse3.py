"""The FMI 3.0 library driven through ctypes as a careless importer might: every fmi3 function
with a state restriction, in every state of co-simulation (Instantiated, InitializationMode,
StepComplete, StepFailed, Terminated) and model exchange (Instantiated, InitializationMode,
EventMode, ContinuousTimeMode, Terminated) the FMI 3.0 standard does not allow it in, and every
function of a feature the FMU does not offer. Each refusal returns fmi3Error, logs a message that
names the function, and leaves the instance as it was (its serialized state is unchanged)."""
import ctypes as C
import os
import pathlib

import pytest
from fmpy import extract, read_model_description

from conftest import ROOT
from refusals import assert_refused_where_not_allowed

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
        tol = phase == "StepFailed"
        assert d.fmi3EnterInitializationMode(self.c, tol, 1e-13, 0.0, False, 0.0) == OK
        if phase == "InitializationMode":
            return self
        if phase == "StepFailed":
            # As in the 2.0 suite: a stiff spool at tolerance 1e-13 exceeds the step's work bound.
            for n, v in [("valve.omega_n", 1e4), ("valve.zeta", 0.01), ("load.mass", 0.01),
                         ("controller.kp", 1e6)]:
                assert self.set_f64(n, v) == OK
        assert d.fmi3ExitInitializationMode(C.c_void_p(self.c)) == OK
        if self.kind == "cs":
            assert self.step(0.0, 1e-3) == OK
            if phase == "StepFailed":
                assert self.step(1e-3, 0.05) == DISCARD
            elif phase == "Terminated":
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


def calls(inst):
    """(function, call, the states the FMI 3.0 standard allows it in for this interface)."""
    d, c = inst.d, C.c_void_p(inst.c)
    pos = (C.c_uint32 * 1)(inst.vr["position"])
    der = (C.c_uint32 * 1)(inst.vr["der(position)"])
    inp = (C.c_uint32 * 1)(inst.vr["pto_force"])
    mode = (C.c_uint32 * 1)(inst.vr["controller.mode"])
    val, ival, x = (C.c_double * 1)(12.0), (C.c_int32 * 1)(1), (C.c_double * 7)()
    one, seven, zero = C.c_size_t(1), C.c_size_t(7), C.c_size_t(0)
    b = [C.c_bool() for _ in range(5)]
    t, n = C.c_double(), C.c_size_t()
    get = {"InitializationMode", "StepComplete", "StepFailed", "Terminated", "EventMode", "ContinuousTimeMode"}
    me = inst.kind == "me"
    rows = [
        ("fmi3EnterInitializationMode", lambda: d.fmi3EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0),
         {"Instantiated"}),
        ("fmi3ExitInitializationMode", lambda: d.fmi3ExitInitializationMode(c), {"InitializationMode"}),
        ("fmi3Terminate", lambda: d.fmi3Terminate(c),
         {"EventMode", "ContinuousTimeMode"} if me else {"StepComplete", "StepFailed"}),
        ("fmi3GetFloat64", lambda: d.fmi3GetFloat64(c, pos, one, val, one), get),
        ("fmi3GetInt32", lambda: d.fmi3GetInt32(c, mode, one, ival, one), get),
        ("fmi3SetFloat64", lambda: d.fmi3SetFloat64(c, inp, one, val, one),
         {"Instantiated", "InitializationMode", "StepComplete", "EventMode", "ContinuousTimeMode"}),
        ("fmi3SetInt32", lambda: d.fmi3SetInt32(c, None, zero, None, zero),
         {"Instantiated", "InitializationMode", "StepComplete", "EventMode"}),
        ("fmi3DoStep", lambda: inst.step(1e-3, 1e-3), set() if me else {"StepComplete"}),
        ("fmi3EnterStepMode", lambda: d.fmi3EnterStepMode(c), set()),
        ("fmi3EvaluateDiscreteStates", lambda: d.fmi3EvaluateDiscreteStates(c), set()),
        ("fmi3EnterConfigurationMode", lambda: d.fmi3EnterConfigurationMode(c), set()),
        ("fmi3GetClock", lambda: d.fmi3GetClock(c, pos, one, None), set()),
        ("fmi3GetAdjointDerivative", lambda: d.fmi3GetAdjointDerivative(c, der, one, pos, one, val, one, val, one),
         set()),
    ]
    me_rows = [
        ("fmi3GetDirectionalDerivative",
         lambda: d.fmi3GetDirectionalDerivative(c, der, one, pos, one, val, one, val, one), get),
        ("fmi3EnterEventMode", lambda: d.fmi3EnterEventMode(c), {"ContinuousTimeMode"}),
        ("fmi3UpdateDiscreteStates", lambda: d.fmi3UpdateDiscreteStates(c, *[C.byref(f) for f in b], C.byref(t)),
         {"EventMode"}),
        ("fmi3EnterContinuousTimeMode", lambda: d.fmi3EnterContinuousTimeMode(c), {"EventMode"}),
        ("fmi3CompletedIntegratorStep", lambda: d.fmi3CompletedIntegratorStep(c, True, C.byref(b[0]), C.byref(b[1])),
         {"ContinuousTimeMode"}),
        ("fmi3SetTime", lambda: d.fmi3SetTime(c, 0.0), {"EventMode", "ContinuousTimeMode"}),
        ("fmi3SetContinuousStates", lambda: d.fmi3SetContinuousStates(c, x, seven), {"ContinuousTimeMode"}),
        ("fmi3GetContinuousStateDerivatives", lambda: d.fmi3GetContinuousStateDerivatives(c, x, seven), get),
        ("fmi3GetContinuousStates", lambda: d.fmi3GetContinuousStates(c, x, seven), get),
        ("fmi3GetNominalsOfContinuousStates", lambda: d.fmi3GetNominalsOfContinuousStates(c, x, seven),
         get | {"Instantiated"}),
        ("fmi3GetNumberOfContinuousStates", lambda: d.fmi3GetNumberOfContinuousStates(c, C.byref(n)),
         get | {"Instantiated"}),
    ]
    return rows + [(name, f, allowed if me else set()) for name, f, allowed in me_rows]


CASES = [("cs", p) for p in ["Instantiated", "InitializationMode", "StepComplete", "StepFailed", "Terminated"]] + \
        [("me", p) for p in ["Instantiated", "InitializationMode", "EventMode", "ContinuousTimeMode", "Terminated"]]


@pytest.mark.parametrize("kind,phase", CASES, ids=[f"{k}-{p}" for k, p in CASES])
def test_every_fmi3_function_in_every_state_it_is_not_allowed_in(fmu3, kind, phase):
    assert_refused_where_not_allowed(lambda: Inst(fmu3, kind).to(phase), calls, phase, f"{kind} {phase}")


def test_a_bad_token_or_event_mode_is_refused_at_instantiation(fmu3):
    md, d = fmu3
    seen = []
    log = LOG(lambda env, status, cat, msg: seen.append(msg.decode()))
    assert not d.fmi3InstantiateModelExchange(b"a", b"{wrong}", None, False, False, None, log)
    assert "instantiationToken" in seen[-1]
    token = md.instantiationToken.encode()
    assert not d.fmi3InstantiateCoSimulation(b"a", token, None, False, False, True, False, None, 0, None, log, None)
    assert "eventModeUsed" in seen[-1]
