"""Executors: run picklable tasks in parallel and yield outcomes as they complete.

Both have one method, ``run(fn, tasks)``, taking ``tasks`` as ``[(task_id, args), …]`` and
yielding ``(task_id, outcome)`` where ``outcome`` is ``{"kind": "result", "value": …}`` or
``{"kind": "timeout" | "crash" | "exception", "reason": str}``. No pool is created inside
model code: the caller passes an executor in (the pymoo ``elementwise_runner`` idea).

* :class:`LocalPool` (default): one worker process per core; a task over its timeout or a
  worker that dies (segfault, OOM kill) is reported and the worker replaced.
* :class:`DaskExecutor`: submits to an existing Dask distributed scheduler
  (``tcp://host:port``) or to a ``LocalCluster`` it starts itself.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import queue
import signal
import time
import traceback
from collections.abc import Callable, Iterable, Iterator
from typing import Any


def _worker_main(inbox, outbox, parent_pid: int) -> None:  # pragma: no cover - runs in a child process
    # Ctrl-C reaches the whole process group: the coordinator alone answers it (it stops the workers
    # busy on its run); a worker that caught it would report its run as failed and go on with the next
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    while True:
        try:
            item = inbox.get(timeout=1.0)
        except queue.Empty:
            if os.getppid() != parent_pid:  # the coordinator was killed: do not linger as an orphan
                return
            continue
        if item is None:
            return
        gen, task_id, fn, args = item
        try:
            value = fn(*args)
            outbox.put((gen, task_id, {"kind": "result", "value": value}))
        except BaseException as exc:  # report, never die silently
            reason = f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=4)}"
            outbox.put((gen, task_id, {"kind": "exception", "reason": reason}))


class JobFailed(RuntimeError):
    """A job run by :func:`gather` did not return: its outcome's kind and reason."""


def _call(fn: Callable, args: tuple) -> Any:
    return fn(*args)


def gather(executor, jobs: list[tuple[Callable, tuple]]) -> list:
    """Run independent jobs ``[(fn, args), …]`` (picklable) on ``executor``; their results in the
    jobs' order. Raises :class:`JobFailed` with the reason of the first job that did not return."""
    results: dict[int, Any] = {}
    for i, outcome in executor.run(_call, list(enumerate(jobs))):
        if outcome["kind"] != "result":
            raise JobFailed(f"job {i} ({getattr(jobs[i][0], '__name__', jobs[i][0])}): {outcome['kind']}: "
                            f"{outcome['reason']}")  # fmt: skip
        results[i] = outcome["value"]
    return [results[i] for i in range(len(jobs))]


class LocalPool:
    """A process pool that survives timeouts and crashed workers, and keeps its workers (with
    their imports) from one ``run`` to the next: a loop cycle's re-simulations start at once.

    Each ``run`` is a generation; a result of an earlier generation (a run abandoned by its
    consumer) is discarded, and a worker still busy with one is replaced."""

    def __init__(self, workers: int = 2, timeout_s: float | None = None, start_method: str = "spawn"):
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.workers = workers
        self.timeout_s = timeout_s
        self._ctx = mp.get_context(start_method)
        self._outbox = None
        self._slots: list[dict] = []
        self._gen = 0

    def _spawn(self):
        inbox = self._ctx.Queue()
        proc = self._ctx.Process(target=_worker_main, args=(inbox, self._outbox, os.getpid()), daemon=True)
        proc.start()
        return {"proc": proc, "inbox": inbox, "task": None, "started": 0.0}

    def _ensure(self, n: int) -> list[dict]:
        if self._outbox is None:
            self._outbox = self._ctx.Queue()
        self._slots = [s for s in self._slots if s["proc"].is_alive()]
        while len(self._slots) < n:
            self._slots.append(self._spawn())
        return self._slots

    def run(self, fn: Callable, tasks: Iterable[tuple[Any, tuple]]) -> Iterator[tuple[Any, dict]]:
        todo = list(tasks)
        if not todo:
            return
        self._gen += 1
        gen = self._gen
        slots = self._ensure(min(self.workers, len(todo)))
        running = 0
        try:
            while todo or running:
                for slot in slots:
                    if slot["task"] is None and todo:
                        task_id, args = todo.pop(0)
                        slot["task"], slot["started"] = task_id, time.monotonic()
                        slot["inbox"].put((gen, task_id, fn, args))
                        running += 1
                try:
                    g, task_id, outcome = self._outbox.get(timeout=0.2)
                except queue.Empty:
                    g = task_id = None
                if task_id is not None and g == gen:
                    for slot in slots:
                        if slot["task"] == task_id:
                            slot["task"] = None
                    running -= 1
                    yield task_id, outcome
                now = time.monotonic()
                for i, slot in enumerate(slots):
                    if slot["task"] is None:
                        continue
                    timed_out = self.timeout_s is not None and now - slot["started"] > self.timeout_s
                    dead = not slot["proc"].is_alive()
                    if timed_out or dead:
                        tid = slot["task"]
                        if timed_out:
                            slot["proc"].kill()
                            outcome = {"kind": "timeout", "reason": f"no result within {self.timeout_s:g} s"}
                        else:
                            outcome = {
                                "kind": "crash",
                                "reason": f"worker process died (exit code {slot['proc'].exitcode})",
                            }
                        slot["proc"].join(5)
                        slots[i] = self._spawn()
                        running -= 1
                        yield tid, outcome
        finally:
            for slot in slots:  # a worker still on this run's task (run abandoned) is not reused
                if slot["task"] is not None:
                    slot["proc"].kill()
                    slot["proc"].join(2)
                    slot["task"] = None

    def close(self) -> None:
        """Stop the idle workers."""
        for slot in self._slots:
            try:
                if slot["proc"].is_alive():
                    slot["inbox"].put(None)
                    slot["proc"].join(2)
            finally:
                if slot["proc"].is_alive():
                    slot["proc"].kill()
                    slot["proc"].join(2)
        self._slots = []

    def __del__(self):
        try:
            self.close()
        except Exception:  # noqa: BLE001 - interpreter shutdown
            pass


class DaskExecutor:
    """Run tasks on a Dask distributed cluster; ``address=None`` starts a LocalCluster."""

    def __init__(self, address: str | None = None, workers: int = 2, timeout_s: float | None = None):
        try:
            from distributed import Client, LocalCluster
        except ImportError as exc:  # pragma: no cover - depends on the install
            raise RuntimeError("the Dask executor needs 'dask[distributed]': pip install 'crosswind[dask]'") from exc
        self.timeout_s = timeout_s
        self._cluster = None
        if address is None:
            self._cluster = LocalCluster(
                n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None
            )
            self.client = Client(self._cluster)
        else:
            self.client = Client(address, timeout="30s")

    def run(self, fn: Callable, tasks: Iterable[tuple[Any, tuple]]) -> Iterator[tuple[Any, dict]]:
        from distributed import as_completed

        futures = {}
        for task_id, args in tasks:
            fut = self.client.submit(fn, *args, pure=False)
            futures[fut] = task_id
        for fut in as_completed(list(futures)):
            task_id = futures[fut]
            try:
                yield task_id, {"kind": "result", "value": fut.result()}
            except Exception as exc:
                yield task_id, {"kind": "exception", "reason": f"{type(exc).__name__}: {exc}"}

    def close(self) -> None:
        self.client.close()
        if self._cluster is not None:
            self._cluster.close()
