"""Chunks of work on a Dask cluster (the optional extra ``hydrocreep[cluster]``).

``--workers N`` starts a local ``dask.distributed`` cluster of N worker processes for the run;
``--scheduler tcp://HOST:8786`` uses a running one (``dask scheduler`` on one machine,
``dask worker tcp://HOST:8786`` on each of the others). A chunk is a pure function of its
arguments (its seed is spawned from the one seed by its index), so the results are the same
whatever the number of workers, and Dask may run a chunk again where a worker died: the chunk
gives the same numbers the second time, and nothing is lost.
"""

from __future__ import annotations

import contextlib
import logging
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from hydrocreep.errors import InputError

__all__ = ["INSTALL_HINT", "RETRIES", "chunk_mapper"]

INSTALL_HINT = "pip install 'hydrocreep[cluster]'"
#: Times a chunk is run again after its worker died.
RETRIES = 3
_CONNECT_TIMEOUT = "10s"


def _distributed() -> Any:
    try:
        import distributed
    except ModuleNotFoundError:
        raise InputError(f"--workers and --scheduler need dask.distributed, which is not installed; install it "
                         f"with: {INSTALL_HINT}") from None
    return distributed


@contextlib.contextmanager
def chunk_mapper(workers: int | None = None, scheduler: str | None = None
                 ) -> Iterator[Callable[[Callable[..., Any], Sequence[tuple[Any, ...]], Any], list[Any]]]:
    """A ``map_chunks`` for :func:`hydrocreep.studies.uncertainty.uncertainty` on a local cluster of
    ``workers`` processes or on the cluster at ``scheduler``.

    Parameters
    ----------
    workers
        the number of local worker processes (1 to 256), or None
    scheduler
        the address of a Dask scheduler (``tcp://HOST:8786``), or None; exactly one of the two

    Yields
    ------
    map_chunks : Callable[[Callable[..., Any], Sequence[tuple[Any, ...]], Any], list[Any]]
        ``map_chunks(function, arguments, progress)``, the results of ``function(*arguments[k])`` in the order of k
    """
    if (workers is None) == (scheduler is None):
        raise InputError("give either --workers N or --scheduler ADDRESS")
    distributed = _distributed()
    with contextlib.ExitStack() as stack:
        if scheduler is not None:
            try:
                client = stack.enter_context(distributed.Client(scheduler, timeout=_CONNECT_TIMEOUT))
            except (OSError, TimeoutError) as error:
                raise InputError(f"--scheduler {scheduler}: no Dask scheduler answers there ({error})") from None
            except ValueError as error:
                raise InputError(f"--scheduler {scheduler!r}: not a scheduler address ({error}); write "
                                 "tcp://HOST:8786") from None
        else:
            assert workers is not None  # one of the two, checked above
            if not 1 <= workers <= 256:
                raise InputError(f"--workers takes 1 to 256 workers; got {workers}")
            # the logs of distributed are not the user's: a chunk that fails reaches them as an
            # error of the run, and a worker whose scheduler closes first at shutdown logs its
            # failed heartbeat (CommClosedError) at ERROR, with a traceback, after a run that
            # succeeded; only a critical one is shown
            cluster = stack.enter_context(distributed.LocalCluster(
                n_workers=workers, threads_per_worker=1, processes=True, silence_logs=logging.CRITICAL,
                # ports the system chooses and no dashboards: runs on one machine never contend. The
                # scheduler serves HTTP (its health routes) even without a dashboard, on 8787 unless
                # told otherwise, and warns on stderr where that port is taken (another cluster)
                scheduler_port=0, dashboard_address=None, worker_dashboard_address=None,
                scheduler_kwargs={"dashboard": False, "dashboard_address": ":0"}))
            client = stack.enter_context(distributed.Client(cluster))

        def map_chunks(function: Callable[..., Any], arguments: Sequence[tuple[Any, ...]],
                       progress: Callable[[int, int], None] | None = None) -> list[Any]:
            futures = [client.submit(function, *chunk, key=f"hydrocreep-chunk-{index}-{id(arguments)}",
                                     retries=RETRIES, pure=False)
                       for index, chunk in enumerate(arguments)]
            order = {future.key: index for index, future in enumerate(futures)}
            results: list[Any] = [None] * len(futures)
            for done, future in enumerate(distributed.as_completed(futures), start=1):
                results[order[future.key]] = future.result()
                if progress is not None:
                    progress(done, len(futures))
            return results

        yield map_chunks
