"""Shared fixtures: the packaged FMU (scripts/test builds it), its unpacked folder, the
reference trajectories in ../shared/reference/, and a helper that drives an FMU instance the way
an importer does."""
import json
import os
import pathlib

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parents[2]
REFERENCE = ROOT.parent / "shared" / "reference"


def fmu_path():
    p = pathlib.Path(os.environ.get("HYDROWAVE_FMU", ROOT / "target" / "fmu" / "HydroWave.fmu"))
    if not p.exists():
        pytest.fail(f"{p} does not exist: run scripts/test, which builds and packages it")
    return p


def n_states():
    """The number of continuous states, as the model description lists their derivatives."""
    return len(read_model_description(str(fmu_path())).derivatives)


@pytest.fixture(scope="session")
def fmu():
    return str(fmu_path())


@pytest.fixture(scope="session")
def unzipdir(fmu, tmp_path_factory):
    return extract(fmu, unzipdir=str(tmp_path_factory.mktemp("fmu")))


@pytest.fixture(scope="session")
def md(fmu):
    return read_model_description(fmu)


class Rig:
    """One FMU instance, driven as an importer drives it."""

    def __init__(self, md, unzipdir, name="rig", params=None, tolerance=None, start=0.0, stop=None, logger=None):
        self.md = md
        self.vars = {v.name: v for v in md.modelVariables}
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="HydroWave", instanceName=name)
        self.messages = []
        if logger is None:
            def logger(_env, _name, status, category, message):
                self.messages.append((status, category.decode(), message.decode()))
        self._instantiate(logger)
        self.slave.setupExperiment(tolerance=tolerance, startTime=start, stopTime=stop)
        self.slave.enterInitializationMode()
        for k, v in (params or {}).items():
            self.set(k, v)
        self.slave.exitInitializationMode()
        self.t = start

    def _instantiate(self, logger):
        """Instantiates with a logger of our own. The FMU always logs with the format "%s" and the
        message as the one variadic argument; on x86-64 a variadic pointer arrives where a sixth
        fixed pointer argument would, so a six-argument callback reads it. (fmpy's logger proxy
        keeps one global Python callback, which a second set of callbacks would overwrite.)"""
        from ctypes import CFUNCTYPE, c_char_p, c_int, c_void_p, cast
        from fmpy import calloc, free
        from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                               fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

        def log6(env, name, status, category, fmt, arg):
            msg = arg if fmt == b"%s" and arg is not None else fmt
            logger(env, name, status, category or b"", msg or b"")

        self._log6 = CFUNCTYPE(None, c_void_p, c_char_p, c_int, c_char_p, c_char_p, c_char_p)(log6)
        cb = fmi2CallbackFunctions()
        cb.logger = cast(self._log6, fmi2CallbackLoggerTYPE)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self._callbacks = cb
        self.slave.instantiate(callbacks=cb)

    def vr(self, name):
        return self.vars[name].valueReference

    def set(self, name, value):
        v = self.vars[name]
        if v.type == "Integer":
            self.slave.setInteger([v.valueReference], [int(value)])
        else:
            self.slave.setReal([v.valueReference], [float(value)])

    def get(self, names):
        return self.slave.getReal([self.vr(n) for n in names])

    def step(self, h):
        self.slave.doStep(self.t, h)
        self.t += h

    def free(self):
        self.slave.terminate()
        self.slave.freeInstance()


@pytest.fixture
def rig_factory(md, unzipdir):
    made = []

    def make(**kw):
        r = Rig(md, unzipdir, **kw)
        made.append(r)
        return r

    yield make
    for r in made:
        try:
            r.slave.freeInstance()
        except Exception:
            pass


def load_reference(name):
    meta = json.loads((REFERENCE / f"{name}.json").read_text())
    data = np.genfromtxt(REFERENCE / f"{name}.csv", delimiter=",", names=True)
    return meta, data
