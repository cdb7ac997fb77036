"""The check both abuse suites (FMI 2.0 and 3.0) make of every state a function is not allowed in."""

ERROR = 3


def assert_refused_where_not_allowed(make, rows_of, phase, where):
    """For each function `rows_of(instance)` lists (name, call, allowed states) that `phase` is not
    among the allowed states of: on a fresh instance from `make()` in that phase, the call returns
    an error, its last log message names the function, and the serialized state is unchanged."""
    probe = make()
    names = [name for name, _, _ in rows_of(probe)]
    probe.free()
    for name in names:
        inst = make()
        call, allowed = next((f, a) for n, f, a in rows_of(inst) if n == name)
        if phase in allowed:
            inst.free()
            continue
        before = inst.snapshot()
        inst.messages.clear()
        status = call()
        assert status == ERROR, f"{name} in {where} returned {status}"
        assert inst.messages and name in inst.messages[-1][-1], (name, where, inst.messages)
        assert inst.snapshot() == before, f"{name} in {where} changed the instance"
        inst.free()
