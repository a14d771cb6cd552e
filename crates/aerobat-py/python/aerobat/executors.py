"""Executors for :func:`aerobat.campaign` on engines without a ``concurrent.futures`` one.

Dask has one (``distributed.Client(...).get_executor()``); Ray (checked up to 2.61) has none —
``ray.util.multiprocessing.Pool`` imitates ``multiprocessing.Pool``, not an ``Executor`` — but
every Ray task's ``ObjectRef`` turns into a ``concurrent.futures.Future`` with ``.future()``, and
:class:`RayExecutor` is that adapter. Ray is not a dependency of aerobat: this module imports it
only when a :class:`RayExecutor` is made.
"""

import concurrent.futures
import threading


class RayExecutor(concurrent.futures.Executor):
    """A ``concurrent.futures.Executor`` whose ``submit(fn, *args, **kwargs)`` runs ``fn`` as a
    Ray task on the cluster ``ray.init`` connected this process to (a local one if it was not
    called).

    ``task_options`` are Ray's ``.options(...)`` of every task (``num_cpus``, ``runtime_env``,
    ``resources``, ...). Each worker runs aerobat with its own thread pool, one thread per core
    of its machine; give ``runtime_env={"env_vars": {"RAYON_NUM_THREADS": "1"}}`` with
    ``num_cpus=1`` to keep Ray's accounting true. ``fn`` and its arguments travel by Ray's
    pickling, so the workers need aerobat installed (the same version). ``shutdown(wait=True)``
    waits for every submitted task; ``cancel_futures=True`` cancels the ones not done.

    >>> import ray, aerobat
    >>> from aerobat.executors import RayExecutor
    >>> ray.init(address="auto")  # doctest: +SKIP
    >>> with RayExecutor(num_cpus=1) as executor:  # doctest: +SKIP
    ...     result = aerobat.campaign("paper", 1000, 7, executor=executor)
    """

    def __init__(self, **task_options):
        import ray

        self._ray = ray
        self._options = task_options
        self._remote = {}
        self._pending = {}
        self._lock = threading.Lock()
        self._shutdown = False

    def submit(self, fn, /, *args, **kwargs):
        with self._lock:
            if self._shutdown:
                raise RuntimeError("cannot submit to a RayExecutor after shutdown")
            task = self._remote.get(fn)
            if task is None:
                task = self._ray.remote(fn)
                if self._options:
                    task = task.options(**self._options)
                self._remote[fn] = task
            ref = task.remote(*args, **kwargs)
            future = ref.future()
            self._pending[future] = ref
        future.add_done_callback(self._forget)
        return future

    def _forget(self, future):
        with self._lock:
            self._pending.pop(future, None)

    def shutdown(self, wait=True, *, cancel_futures=False):
        with self._lock:
            self._shutdown = True
            pending = dict(self._pending)
        if cancel_futures:
            for future, ref in pending.items():
                if not future.done():
                    self._ray.cancel(ref)
        if wait:
            concurrent.futures.wait(list(pending))
