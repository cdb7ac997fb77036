"""A boom cylinder of a crane (160/100 mm, lifting on its full bore, 120 bar) is a rig everywhere
one is described: 13 t is accepted by hydrowave.Rig and by the FMU, 30 t is refused by both with
the supply, the area and the heaviest load the message gives."""
import math

import pytest
from fmpy.fmi1 import FMICallException

import hydrowave as hw

BOOM = {"cylinder.bore": 0.16, "cylinder.rod": 0.1, "cylinder.rod_a": 0.0, "cylinder.stroke": 1.0,
        "load.inclination": -math.pi / 2, "supply.pressure": 120e5}
LIMIT = ["load.mass = 30000 kg", "120.0 bar", "2.0106e-2 m2", "241.3 kN", "at most 24603 kg"]


def test_the_python_rig_takes_13_t_and_refuses_30_t():
    df = hw.Rig({**BOOM, "load.mass": 13000.0}).simulate(0.5, valve_command=0.0, progress=False)
    # Started from the pressures that hold it, the boom stays where it is.
    assert abs(df["position"].iloc[-1] - df["position"].iloc[0]) < 1e-3
    with pytest.raises(hw.ParameterError) as e:
        hw.Rig({**BOOM, "load.mass": 30000.0})
    for part in LIMIT:
        assert part in str(e.value), str(e.value)


def test_the_fmu_takes_13_t_and_refuses_30_t_with_the_numbers(rig_factory):
    rig = rig_factory(params={**BOOM, "load.mass": 13000.0}, stop=1.0)
    rig.step(1e-3)
    said = []
    with pytest.raises(FMICallException):
        rig_factory(params={**BOOM, "load.mass": 30000.0}, stop=1.0, name="heavy",
                    logger=lambda _env, _name, _status, _category, message: said.append(message.decode()))
    text = "\n".join(said)
    for part in LIMIT:
        assert part in text, text
