"""The Dask engine: an embedded LocalCluster on 127.0.0.1 (one worker process per core, one
thread each: the per-sample path is plain Python), its dashboard off unless asked for, or an
existing scheduler."""

from __future__ import annotations

import os


class FleetError(RuntimeError):
    """The engine cannot be had (a scheduler that does not answer), in one line."""


def open_client(scheduler: str = "", workers: int = 0, dashboard: bool = False):
    """A dask.distributed Client: to ``scheduler`` (tcp://HOST:PORT), or to a new LocalCluster
    of ``workers`` processes (0: the cores) bound to 127.0.0.1."""
    from dask.distributed import Client, LocalCluster

    if scheduler:
        try:
            return Client(scheduler, timeout="10s")
        except (OSError, TimeoutError) as exc:
            raise FleetError(f"no Dask scheduler answers at {scheduler}: "
                             f"{type(exc).__name__}") from exc
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           host="127.0.0.1",
                           dashboard_address="127.0.0.1:8787" if dashboard else None)
    return Client(cluster)
