"""An event-naive model-exchange importer, as fmusim is: fmpy's low-level FMU2Model/FMU3Model and
fmpy's CVODE, restarting the integrator only where the FMU says so (valuesOfContinuousStatesChanged
or nominalsOfContinuousStatesChanged), never on its own at an event. CVODE keeps its history (and
its internal time, which runs past the event) unless it is restarted, so an FMU that does not ask
for a restart where its right-hand side jumps is integrated across the jump with the old history."""
import ctypes

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model
from fmpy.fmi3 import FMU3Model
from fmpy.sundials import CVodeSolver


class _Nothing:
    def apply(self, *_args, **_kw):
        pass


def simulate(fmu, stop_time, start_values, input_edges, input_name, rtol=1e-8, output_interval=1e-3,
             restart="when_told"):
    """Runs `fmu` in model exchange to `stop_time`. `input_edges` is a list of (time, value) at which
    `input_name` jumps (an input event there, as fmusim makes of an input table). `restart` is
    "when_told" (restart where the FMU's flags say) or "never". Returns (time, {name: array}) at
    every output point, and the number of restarts."""
    md = read_model_description(fmu)
    unzip = extract(fmu)
    fmi3 = md.fmiVersion.startswith("3")
    cls = FMU3Model if fmi3 else FMU2Model
    m = cls(guid=md.instantiationToken if fmi3 else md.guid, unzipDirectory=unzip,
            modelIdentifier=md.modelExchange.modelIdentifier, instanceName="naive")
    m.instantiate()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    kinds = {v.name: v.type for v in md.modelVariables}

    def set_value(name, value):
        if kinds[name] in ("Integer", "Int32"):
            (m.setInt32 if fmi3 else m.setInteger)([vr[name]], [int(value)])
        else:
            (m.setFloat64 if fmi3 else m.setReal)([vr[name]], [float(value)])

    def get(names):
        return (m.getFloat64 if fmi3 else m.getReal)([vr[n] for n in names])

    edges = sorted(input_edges)
    if fmi3:
        m.enterInitializationMode(tolerance=rtol, startTime=0.0)
    else:
        m.setupExperiment(tolerance=rtol, startTime=0.0)
        m.enterInitializationMode()
    for k, v in start_values.items():
        set_value(k, v)
    value_now = [v for t, v in edges if t <= 0.0]
    if value_now:
        set_value(input_name, value_now[-1])
    edges = [(t, v) for t, v in edges if t > 0.0]
    m.exitInitializationMode()
    update = m.updateDiscreteStates if fmi3 else m.newDiscreteStates

    def event_iteration():
        while True:
            need, terminate, nominals, values, defined, nxt = update()
            told = nominals or values
            if not need:
                return told, (nxt if defined else np.inf)

    _, next_event = event_iteration()
    m.enterContinuousTimeMode()
    nx = len(md.derivatives)
    solver = CVodeSolver(nx=nx, nz=0, get_x=m.getContinuousStates, set_x=m.setContinuousStates,
                         get_dx=m.getContinuousStateDerivatives if fmi3 else m.getDerivatives,
                         get_z=m.getEventIndicators, get_nominals=m.getNominalsOfContinuousStates,
                         set_time=m.setTime, input=_Nothing(), startTime=0.0, maxStep=stop_time / 50,
                         relativeTolerance=rtol, maxNumSteps=100000)
    names = ["position", "pressure_a", "pressure_b", "command"]
    times, rows, restarts = [0.0], [get(names)], 0
    t, n = 0.0, 0
    while t < stop_time - 1e-12:
        regular = (n + 1) * output_interval
        t_input = edges[0][0] if edges else np.inf
        t_next = min(regular, t_input, next_event, stop_time)
        _, _, t = solver.step(t, t_next)
        t = t_next
        m.setTime(t)
        input_event = abs(t - t_input) < 1e-12
        time_event = abs(t - next_event) < 1e-12
        if input_event or time_event:
            m.enterEventMode()
            while edges and abs(edges[0][0] - t) < 1e-12:
                set_value(input_name, edges.pop(0)[1])
            told, next_event = event_iteration()
            m.enterContinuousTimeMode()
            if told and restart == "when_told":
                solver.reset(t)
                restarts += 1
        if abs(t - regular) < 1e-12:
            n += 1
            times.append(t)
            rows.append(get(names))
    m.terminate()
    m.freeInstance()
    rows = np.array(rows)
    return np.array(times), {k: rows[:, i] for i, k in enumerate(names)}, restarts
