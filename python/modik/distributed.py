"""A split ranking on a cluster engine: Ray, or any ``concurrent.futures``
executor.

A pool's configurations are numbered, and ``modik.rank(..., shard=(i, n))``
ranks the i-th of n contiguous ranges of them, returning the part as a JSON
string. The parts are independent: any engine can run them anywhere, and
``modik.merge(parts)`` joins them into exactly the results of one
``modik.rank`` (same configurations, numbers, ranks and ties), then verifies
the best by the exact tracker.

:func:`rank_shard` is that one task, on plain data (catalog as JSON text,
path as an array), so it pickles to any worker. :func:`rank_executor` runs
the shards on an executor (e.g. ``ProcessPoolExecutor``) and
:func:`rank_ray` on Ray.
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from ._modik import Catalog, Path, merge, rank

PathLike = Union[Path, np.ndarray]


def _plain(catalog: Catalog, path: PathLike) -> Tuple[str, str, np.ndarray, Optional[np.ndarray], str]:
    """The catalog and path as plain data for a worker."""
    if not isinstance(path, Path):
        path = Path(np.asarray(path, dtype=float))
    return catalog.to_json(), catalog.source, path.points, path.times, path.source


def rank_shard(
    catalog_json: str,
    catalog_source: str,
    points: np.ndarray,
    times: Optional[np.ndarray],
    path_source: str,
    shard: Tuple[int, int],
    threads: Optional[int] = 1,
    options: Optional[Dict[str, Any]] = None,
) -> str:
    """Ranks part ``shard = (i, n)`` of a pool on a path, both given as plain
    data, and returns the part as a JSON string for :func:`modik.merge`.

    ``options`` are :func:`modik.rank`'s keywords (``top``, ``sort_by``,
    ``weights``, ``method``, ``placement``, ``start``, ``verify``,
    ``dedup``, ``max_configurations``); every shard of one ranking must get
    the same. ``threads`` caps the task's worker threads (default one: one
    task per core).
    """
    catalog = Catalog._restore(catalog_json, catalog_source)
    path = Path(points, times, source=path_source)
    return rank(catalog, path, shard=tuple(shard), threads=threads, **(options or {}))


def _tasks(catalog: Catalog, path: PathLike, shards: int) -> List[Tuple[Any, ...]]:
    if not isinstance(shards, int) or shards < 1:
        raise ValueError(f"shards={shards!r}: expected a whole number of at least 1")
    plain = _plain(catalog, path)
    return [(*plain, (index, shards)) for index in range(shards)]


def rank_executor(
    executor: Any,
    catalog: Catalog,
    path: PathLike,
    shards: int,
    *,
    threads_per_task: Optional[int] = 1,
    **options: Any,
) -> List[Dict[str, Any]]:
    """Ranks ``catalog`` on ``path`` split into ``shards`` parts run on
    ``executor`` (anything with ``submit``, such as
    ``concurrent.futures.ProcessPoolExecutor``), and merges them: the
    results of ``modik.rank(catalog, path, **options)``.
    """
    futures = [
        executor.submit(rank_shard, *task, threads_per_task, options)
        for task in _tasks(catalog, path, shards)
    ]
    return merge([future.result() for future in futures])


def rank_ray(
    catalog: Catalog,
    path: PathLike,
    shards: int,
    *,
    threads_per_task: int = 1,
    **options: Any,
) -> List[Dict[str, Any]]:
    """Ranks ``catalog`` on ``path`` split into ``shards`` Ray tasks (each
    asking Ray for ``threads_per_task`` CPUs and using that many threads),
    and merges them: the results of ``modik.rank(catalog, path, **options)``.

    Connects to the Ray cluster ``ray.init()`` started or joined; without
    one, Ray starts a local one (its default). Needs ``pip install ray``.
    """
    import ray

    task = ray.remote(num_cpus=threads_per_task)(rank_shard)
    tasks = _tasks(catalog, path, shards)
    # The points are the bulk of a task's arguments: stored once.
    points = ray.put(tasks[0][2]) if tasks else None
    refs = [
        task.remote(t[0], t[1], points, t[3], t[4], t[5], threads_per_task, options)
        for t in tasks
    ]
    return merge(ray.get(refs))


__all__: Sequence[str] = ["rank_executor", "rank_ray", "rank_shard"]
