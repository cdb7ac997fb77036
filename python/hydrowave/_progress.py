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
            b.n = min(done, total)
            if what and unit == "%":
                b.set_postfix_str(what.split(": ", 2)[-1][:40], refresh=False)
            b.refresh()

        yield tick


def _tqdm():
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    return tqdm
