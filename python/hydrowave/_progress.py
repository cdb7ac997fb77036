"""Progress bars for long calls: tqdm when it is installed (``tqdm.auto``, so a notebook gets
its widget), nothing otherwise."""

from __future__ import annotations

from contextlib import contextmanager


@contextmanager
def bar(show, total: float, unit: str, desc: str):
    """Yields a ``callback(done, total, what)`` for the core, or None when no bar is wanted.

    ``show`` is True (a bar if tqdm is installed), False (none) or a callable that receives
    ``(done, total, what)`` itself.
    """
    if callable(show):
        yield show
        return
    tqdm = _tqdm() if show else None
    if tqdm is None:
        yield None
        return
    with tqdm(total=total, unit=unit, desc=desc, leave=False) as b:

        def tick(done, _total, what):
            if what and unit == "%":
                b.set_postfix_str(what.split(": ", 2)[-1].split(" (")[0][:40], refresh=False)
            # update() redraws at most every mininterval: a notebook's output stays short.
            b.update(max(0.0, min(done, total) - b.n))

        yield tick


def _tqdm():
    """tqdm's notebook widget when ipywidgets can draw it, its text bar otherwise."""
    try:
        from tqdm.std import tqdm
    except ImportError:
        return None
    try:
        import ipywidgets  # noqa: F401
        from IPython import get_ipython

        if get_ipython() is not None and "IPKernelApp" in get_ipython().config:
            from tqdm.notebook import tqdm
    except (ImportError, AttributeError):
        pass
    return tqdm
