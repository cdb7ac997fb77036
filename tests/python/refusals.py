"""The checks both abuse suites (FMI 2.0 and 3.0) make of a function in a state: refused where the
standard does not allow it, accepted where it does."""

OK, ERROR = 0, 3


def _each_row(make, rows_of):
    """Yields (name, instance, call, allowed states) for each row of `rows_of`, every one on a fresh
    instance from `make()` (freed afterwards)."""
    probe = make()
    count = len(rows_of(probe))
    probe.free()
    for i in range(count):
        inst = make()
        name, call, allowed = rows_of(inst)[i]
        try:
            yield name, inst, call, allowed
        finally:
            inst.free()


def assert_refused_where_not_allowed(make, rows_of, phase, where):
    """For each function `rows_of(instance)` lists (name, call, allowed states) that `phase` is not
    among the allowed states of: on a fresh instance from `make()` in that phase, the call returns
    an error, its last log message names the function, and the serialized state is unchanged."""
    for name, inst, call, allowed in _each_row(make, rows_of):
        if phase in allowed:
            continue
        before = inst.snapshot()
        inst.messages.clear()
        status = call()
        assert status == ERROR, f"{name} in {where} returned {status}"
        assert inst.messages and name in inst.messages[-1][-1], (name, where, inst.messages)
        assert inst.snapshot() == before, f"{name} in {where} changed the instance"


def assert_accepted_where_allowed(make, rows_of, phase, where):
    """For each function `rows_of(instance)` lists with `phase` among its allowed states: on a fresh
    instance in that phase, the call (with valid arguments) returns OK and logs no error."""
    for name, inst, call, allowed in _each_row(make, rows_of):
        if phase not in allowed:
            continue
        inst.messages.clear()
        status = call()
        assert status == OK, f"{name} in {where} returned {status}: {inst.messages}"
        assert not [m for m in inst.messages if m[0] == ERROR], (name, where, inst.messages)
