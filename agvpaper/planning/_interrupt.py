"""Ctrl-C during a long compiled call: :func:`interruptible`.

CPython handles a signal in the main thread, between bytecodes. A numba kernel that builds
Python-visible containers (lists, heaps) while a SIGINT is pending returns "a result with an
exception set" (a ``SystemError``), or crashes, instead of letting ``KeyboardInterrupt`` through.
:func:`interruptible` runs such a kernel in a worker thread (the kernels release the GIL) while
the main thread waits in short, interruptible joins: Ctrl-C raises ``KeyboardInterrupt`` in the
main thread at once. The worker cannot be stopped from outside; it finishes its call in the
background (a daemon thread, so it never keeps the process alive) and its result is dropped.
Calls from any other thread (e.g. the workers of :func:`agvpaper.plan_many`) run directly:
signals never reach them.

(A*'s kernel needs none of this: it keeps only flat arrays and runs in bounded chunks, see
:mod:`agvpaper.planning._astar_kernel`.)

Examples
--------
>>> interruptible(sum, [1, 2, 3])
6
"""

from __future__ import annotations

import threading

__all__ = ["interruptible"]

#: Seconds between two checks of the waiting main thread.
POLL_S = 0.05


def interruptible(fn, *args):
    """``fn(*args)``, interruptible by Ctrl-C when called from the main thread."""
    if threading.current_thread() is not threading.main_thread():
        return fn(*args)
    box: dict = {}

    def run():
        try:
            box["out"] = fn(*args)
        except BaseException as exc:  # handed to the caller below
            box["exc"] = exc

    worker = threading.Thread(target=run, name="agvpaper-kernel", daemon=True)
    worker.start()
    while worker.is_alive():
        worker.join(POLL_S)
    if "exc" in box:
        raise box["exc"]
    return box["out"]
