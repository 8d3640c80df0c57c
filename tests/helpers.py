"""Picklable task functions for executor tests (worker processes import this module)."""

import os
import time


def square(x):
    return x * x


def boom(x):
    raise RuntimeError(f"bad design {x}")


def die(x):
    os._exit(7)


def sleepy(x):
    time.sleep(x)
    return x


def pid_after(seconds: float) -> int:
    """The worker's process id, after a pause [s]."""
    time.sleep(seconds)
    return os.getpid()


def mark_then_sleep(marker: str, seconds: float) -> int:
    """Writes the worker's process id to ``marker`` (a file path), then pauses [s]; returns the id."""
    with open(marker + ".tmp", "w") as f:
        f.write(str(os.getpid()))
    os.replace(marker + ".tmp", marker)  # whole, or not there
    time.sleep(seconds)
    return os.getpid()
