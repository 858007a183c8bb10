"""The shard functions on two engines: a process pool and Ray. Both merge
to exactly the results of one `modik.rank`."""

from concurrent.futures import ProcessPoolExecutor

import modik
from conftest import pool_prefix
from modik.distributed import rank_executor, rank_ray


def test_process_pool_shards_merge_to_one_rank():
    pool = pool_prefix(6)
    path = modik.Path.curve("curved-sinusoid", dt=0.02)
    whole = modik.rank(pool, path, top=15, sort_by="mean-error")
    with ProcessPoolExecutor(max_workers=2) as executor:
        merged = rank_executor(executor, pool, path, 5, top=15, sort_by="mean-error")
    assert merged == whole


def test_ray_shards_merge_to_one_rank(ray_cluster):
    pool = pool_prefix(7)
    path = modik.Path.curve("curved-sinusoid", dt=0.02)
    whole = modik.rank(pool, path, top=10)
    assert rank_ray(pool, path, 8, top=10) == whole
    # A path given as an array, and a verified-all ranking.
    points = path.points
    assert rank_ray(pool_prefix(4), points, 3, verify="all") == modik.rank(
        pool_prefix(4), points, verify="all")
