"""Ctrl-C as a user gives it, for the tests of runs that must stop on it."""
import contextlib
import os
import signal
import threading


@contextlib.contextmanager
def interrupted_after(seconds):
    """A SIGINT to this process after `seconds`, heard as Ctrl-C even where the test runner set
    SIGINT aside: a background job of a non-interactive shell starts with it ignored (Python
    then keeps it ignored), and a pytest-xdist worker handles it itself; in neither would a
    KeyboardInterrupt come."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        yield
    finally:
        timer.join()
        signal.signal(signal.SIGINT, previous)
