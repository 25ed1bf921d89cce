"""Road tables built once per road and drive: a bounded cache in front of :meth:`Road.time_table`.

Synthesising a table is the costly part of a short run (400 harmonics at every node of a
10.24 s drive take longer than the core's RK4 run over it), and a fit or a sweep asks for the
same table thousands of times. :func:`cached_time_table` returns the table built the first time
for the same road object and grid (speed, step, start, number of nodes); the arrays of a cached
table are read-only, so no caller can change what the next one gets.

Roads are treated as immutable (every road of :mod:`shockheat.road` is): a road changed in place
after its first table would be served its old table (call :func:`clear_table_cache`). A road that
cannot be weakly referenced is not cached. The cache holds at most :data:`TABLE_CACHE_BYTES` of
tables (the least recently used dropped first; the newest table is always kept) and drops a
road's tables when the road is garbage collected.
"""

from __future__ import annotations

import math
import threading
import weakref
from collections import OrderedDict, deque

from .base import Road, RoadTable

__all__ = ["TABLE_CACHE_BYTES", "cached_time_table", "clear_table_cache"]

#: Most bytes of road tables the cache keeps (an hour's drive at 1 ms steps is 58 MB).
TABLE_CACHE_BYTES = 256 * 2**20

_Key = tuple[int, float, float, float, float]
_tables: OrderedDict[_Key, tuple[weakref.ref[Road], RoadTable]] = OrderedDict()
_bytes = 0
_lock = threading.Lock()
#: Ids of garbage-collected roads whose tables are still to be dropped (:func:`_purge`): the
#: collector may run a road's finalizer inside any allocation, also one made while ``_lock`` is
#: held, where waiting for the (non-reentrant) lock would hang the thread.
_collected: deque[int] = deque()


def _size(table: RoadTable) -> int:
    return int(table.zr.nbytes + table.zr_dot.nbytes)


def _forget_road(road_id: int) -> None:
    """The finalizer of a cached road: its tables dropped now when the lock is free, else at the
    next locked access (never waits for the lock)."""
    _collected.append(road_id)
    if _lock.acquire(blocking=False):
        try:
            _purge()
        finally:
            _lock.release()


def _purge() -> None:
    """Drop the tables of the roads collected since the last call; with ``_lock`` held."""
    global _bytes
    while _collected:
        road_id = _collected.popleft()
        for key in [k for k in _tables if k[0] == road_id]:
            _bytes -= _size(_tables.pop(key)[1])


def cached_time_table(road: Road, speed: float, t_end: float, dt: float = 1e-3, t0: float = 0.0) -> RoadTable:
    """``road.time_table(speed, t_end, dt, t0)`` [speed m/s, times s], built once per road and grid.

    Two requests share a table when they ask the same road object for the same speed, step and
    start and the same number of nodes (so ``t_end`` may differ within one step); the table is
    the one :meth:`Road.time_table` built, bit for bit.
    """
    try:
        reference = weakref.ref(road)
        key: _Key = (id(road), float(speed), float(dt), float(t0), float(math.ceil((t_end - t0) / dt - 1e-9)))
    except (TypeError, ValueError, ZeroDivisionError, OverflowError):
        return road.time_table(speed, t_end, dt=dt, t0=t0)  # not cacheable: the road says why if invalid
    with _lock:
        _purge()
        hit = _tables.get(key)
        if hit is not None and hit[0]() is road:
            _tables.move_to_end(key)
            return hit[1]
    table = road.time_table(speed, t_end, dt=dt, t0=t0)  # validates; only valid grids are stored
    table.zr.setflags(write=False)
    table.zr_dot.setflags(write=False)
    _store(key, reference, table)
    return table


def _store(key: _Key, reference: weakref.ref[Road], table: RoadTable) -> None:
    global _bytes
    road = reference()
    if road is None:
        return
    with _lock:
        _purge()
        first_for_road = not any(k[0] == key[0] for k in _tables)
        old = _tables.pop(key, None)
        if old is not None:
            _bytes -= _size(old[1])
        _tables[key] = (reference, table)
        _bytes += _size(table)
        while _bytes > TABLE_CACHE_BYTES and len(_tables) > 1:
            _bytes -= _size(_tables.popitem(last=False)[1][1])
    if first_for_road:
        weakref.finalize(road, _forget_road, key[0])


def clear_table_cache() -> None:
    """Drop every cached road table."""
    global _bytes
    with _lock:
        _collected.clear()
        _tables.clear()
        _bytes = 0
