"""The Dask side of a study (tethys.sweep): the client a study runs on, and the LocalCluster it
starts when given none, with the refusals that keep a start from hanging (a scheduler that does
not answer, workers that do not come, a main script the workers cannot import again)."""
import os
import sys
import time
from typing import Optional


class StudyError(ValueError):
    """A study that cannot start: what is wrong, and where (the study's key)."""


#: [s] How long a study waits for a scheduler to answer, for its first worker, and for a
#: LocalCluster's workers to start, before it gives up with a StudyError.
CONNECT_TIMEOUT_S, WORKERS_TIMEOUT_S = 30.0, 120.0
_SPAWN_MARKER = "TETHYS_SWEEP_SPAWN_MARKER"
_GUARD_REMEDY = ("put the study under `if __name__ == \"__main__\":` (Dask's worker processes "
                 "import the main script again, and without the guard each starts a study of its "
                 "own), or give sweep.run a client= or scheduler=")


def refuse_in_worker_import():
    """In a LocalCluster's worker process that is importing the main script again (a script
    without the `__main__` guard): tell the parent why, through the file it named, and end this
    process (the parent then refuses the study within seconds instead of waiting)."""
    pid, _, marker = os.environ.get(_SPAWN_MARKER, "").partition(":")
    if not marker or pid == str(os.getpid()):
        return
    try:
        with open(marker, "w") as f:
            f.write("a worker process imported the study's script again and reached "
                    "sweep.run: " + _GUARD_REMEDY)
    finally:
        os._exit(3)


def _check_main_importable():
    """Refuses a study whose main script Dask's spawned workers cannot import: one read from
    standard input (`python3 - <<EOF`), whose __file__ names no file."""
    main = sys.modules.get("__main__")
    path = getattr(main, "__file__", None)
    if path is not None and not os.path.isfile(path):
        raise StudyError(f"the script running the study is {path!r}, not a file: Dask's worker "
                         "processes import the main script again and cannot import this one; "
                         "save it to a file (with the `if __name__ == \"__main__\":` guard), or "
                         "give sweep.run a client= or scheduler=")


def local_cluster(n: int):
    """A LocalCluster of n worker processes, started within WORKERS_TIMEOUT_S, or a StudyError
    (within seconds when a worker re-imports a script without the `__main__` guard)."""
    import logging
    import tempfile
    import threading
    from distributed import LocalCluster
    _check_main_importable()
    fd, marker = tempfile.mkstemp(prefix="tethys-sweep-")
    os.close(fd)
    os.environ[_SPAWN_MARKER] = f"{os.getpid()}:{marker}"  # (the workers inherit it)
    made: dict = {}

    def start():  # (in a daemon thread: a start that never ends must not hold the exit)
        try:
            made["cluster"] = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=logging.ERROR)
        except BaseException as e:  # (re-raised in the caller's thread)
            made["error"] = e

    starter = threading.Thread(target=start, name="tethys-sweep-cluster", daemon=True)
    try:
        starter.start()
        deadline = time.monotonic() + WORKERS_TIMEOUT_S
        while starter.is_alive():
            starter.join(0.2)
            with open(marker) as f:
                reason = f.read()
            if reason:
                raise StudyError(reason)
            if time.monotonic() > deadline:
                raise StudyError(f"the LocalCluster's {n} worker process(es) did not start in "
                                 f"{WORKERS_TIMEOUT_S:.0f} s")
        if "error" in made:
            raise made["error"]
        return made["cluster"]
    finally:
        del os.environ[_SPAWN_MARKER]
        os.unlink(marker)


def client_for(client, scheduler: Optional[str], workers: Optional[int]):
    """The Dask client to use and whether this call owns it (and its cluster)."""
    from distributed import Client
    if client is not None:
        return client, None
    if scheduler is not None:
        try:
            connected = Client(scheduler, timeout=CONNECT_TIMEOUT_S)
        except (OSError, TimeoutError) as e:
            raise StudyError(f"the scheduler {scheduler!r} did not answer in "
                             f"{CONNECT_TIMEOUT_S:.0f} s ({e})") from None
        try:
            connected.wait_for_workers(1, timeout=WORKERS_TIMEOUT_S)
        except TimeoutError:
            connected.close()
            raise StudyError(f"no worker joined the scheduler {scheduler!r} in "
                             f"{WORKERS_TIMEOUT_S:.0f} s") from None
        return connected, None
    cluster = local_cluster(workers or os.cpu_count() or 1)
    return Client(cluster), cluster
