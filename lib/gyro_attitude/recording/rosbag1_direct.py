"""ROS 1 bags (v2.0) read directly: the index, the topic's messages in rosbags' order, the chunks.

The format: after "#ROSBAG V2.0\n", records of [header length u32][header: "name=value"
fields, each after its u32 length][data length u32][data]. The index (connection records,
chunk info records at the bag header's index_pos, and after each chunk its index data
records: per connection (sec u32, nsec u32, offset u32) of every message in the uncompressed
chunk) is parsed with numpy from a memory map; the messages are ordered as rosbags 0.11
orders them (receive time, ties by the connection's place in the index section, then index
order); each chunk (none, bz2 or lz4) is decompressed once when its messages are reached (or,
compressed, a bounded number of chunks ahead in a pool of threads: bz2 and lz4 release the
GIL), and its message data records gathered at the index offsets as one (n, length) byte array
(or only the bytes the caller names of each, as a bag_layout.Gathered), every record header
checked against the first. What this module cannot read raises
bag_layout.Irregular, and recording.bags leaves the bag, or the rest of it, to rosbags.

API
---
read_index
    The connections and chunks of a bag's index.
message_order
    The topic's messages in rosbags' order, as arrays.
batches
    The topic's raw messages, a chunk at a time, with their receive times.
"""

from __future__ import annotations

import os
from contextlib import ExitStack
from pathlib import Path

import numpy as np

from .bag_layout import Gathered, Irregular

__all__ = ["read_index", "message_order", "batches"]

_ROSBAG_MAGIC = b"#ROSBAG V2.0\n"
# the op codes of the records
_OP_MSGDATA, _OP_BAGHEADER, _OP_IDXDATA, _OP_CHUNK, _OP_CHUNK_INFO, _OP_CONNECTION = range(2, 8)
_INDEX_DTYPE = np.dtype([("sec", "<u4"), ("nsec", "<u4"), ("offset", "<u4")])




def _u32(buf, pos: int) -> int:
    if pos + 4 > len(buf):
        raise Irregular("a record runs past the end")
    return int.from_bytes(buf[pos:pos + 4], "little")


def _header_fields(buf, start: int, end: int) -> dict:
    """{name: (value's offset in buf, value bytes)} of a record header's "name=value" fields."""
    fields, pos = {}, start
    while pos < end:
        size = _u32(buf, pos)
        name, sep, value = bytes(buf[pos + 4:pos + 4 + size]).partition(b"=")
        if not sep or pos + 4 + size > end:
            raise Irregular("a header field that cannot be parsed")
        fields[name.decode()] = (pos + 4 + len(name) + 1, value)
        pos += 4 + size
    return fields


def _record(buf, pos: int, op: int):
    """(header fields, data offset, data length, next record's offset) of the record at pos,
    which must be of the op code ``op``."""
    end = pos + 4 + _u32(buf, pos)
    fields = _header_fields(buf, pos + 4, end)
    length = _u32(buf, end)
    if fields.get("op", (0, b""))[1] != bytes([op]) or end + 4 + length > len(buf):
        raise Irregular(f"a record that is not of op {op:#04x}")
    return fields, end + 4, length, end + 4 + length


def read_index(path: Path) -> dict:
    """The index of a ROS 1 v2.0 bag read as rosbags reads it: its connections (in the order of
    the index section) and, chunk by chunk (in the order of its chunk info records), where the
    chunk's data lies and its index data entries (conn, sec, nsec, offset). Raises Irregular
    for anything rosbags' reader should be left to (an encrypted, unindexed or empty bag, an
    index data version other than 1)."""
    import mmap
    with open(path, "rb") as f:
        try:
            buf = mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ)
        except ValueError:                   # an empty file
            raise Irregular("empty") from None
    with buf:
        if buf[:len(_ROSBAG_MAGIC)] != _ROSBAG_MAGIC:
            raise Irregular("not a ROS 1 v2.0 bag")
        fields, *_ = _record(buf, len(_ROSBAG_MAGIC), _OP_BAGHEADER)
        if fields.get("encryptor", (0, b""))[1]:
            raise Irregular("encrypted")
        index_pos, conn_count, chunk_count = (int.from_bytes(fields[k][1], "little") for k in
                                              ("index_pos", "conn_count", "chunk_count"))
        if not index_pos or not chunk_count:
            raise Irregular("unindexed or empty")
        pos, connections, infos = index_pos, [], []
        for _ in range(conn_count):
            fields, start, length, pos = _record(buf, pos, _OP_CONNECTION)
            inner = {k: v.decode() for k, (_, v) in _header_fields(buf, start,
                                                                    start + length).items()}
            connections.append((int.from_bytes(fields["conn"][1], "little"),
                                fields["topic"][1].decode(), inner))
        for _ in range(chunk_count):
            fields, start, length, pos = _record(buf, pos, _OP_CHUNK_INFO)
            if fields["ver"][1] != b"\x01\x00\x00\x00":
                raise Irregular("chunk info version")
            infos.append((int.from_bytes(fields["chunk_pos"][1], "little"),
                          int.from_bytes(fields["count"][1], "little")))
        chunks = []
        for chunk_pos, count in infos:
            fields, start, length, pos = _record(buf, chunk_pos, _OP_CHUNK)
            entries = []
            for _ in range(count):
                index, data, size, pos = _record(buf, pos, _OP_IDXDATA)
                if index["ver"][1] != b"\x01\x00\x00\x00" or size % 12:
                    raise Irregular("index data version")
                entries.append((int.from_bytes(index["conn"][1], "little"),
                                np.frombuffer(buf[data:data + size], dtype=_INDEX_DTYPE)))
            chunks.append((fields["compression"][1].decode(), start, length, entries))
    return {"connections": connections, "chunks": chunks}


def message_order(index: dict, conn_ids: list) -> dict:
    """The topic's messages in rosbags' order: by receive time, ties by the connection's place
    in the index section (heapq.merge of the connections' indexes), then in index order (each
    connection's index sorted stably); as arrays of time (ns), chunk number, offset, conn."""
    rank = {c: k for k, c in enumerate(conn_ids)}
    parts = [(np.full(len(e), rank[c]), np.full(len(e), k), e, np.full(len(e), c))
             for k, (_, _, _, entries) in enumerate(index["chunks"])
             for c, e in entries if c in rank]
    if not parts:
        return {"time": np.zeros(0, np.int64)}
    ranks, chunk_no, e, conn = (np.concatenate(x) for x in zip(*parts))
    time = e["sec"].astype(np.int64) * 1_000_000_000 + e["nsec"]
    order = np.lexsort((np.arange(len(time)), ranks, time))
    chunk_no = chunk_no[order]
    by_chunk = np.argsort(chunk_no, kind="stable")       # each chunk's messages, in order
    bounds = np.searchsorted(chunk_no[by_chunk], np.arange(len(index["chunks"]) + 1))
    return {"time": time[order], "chunk": chunk_no, "sec": e["sec"][order],
            "nsec": e["nsec"][order], "offset": e["offset"][order].astype(np.int64),
            "conn": conn[order].astype(np.uint32),
            "of_chunk": [by_chunk[a:b] for a, b in zip(bounds[:-1], bounds[1:])]}


def _messages(buf, sec, nsec, offset, conn, narrow=None):
    """The message data at ``offset`` in one decompressed chunk, gathered with numpy: when the
    messages are of one length, an (n, length) uint8 array, or (narrow(first message) giving the
    offsets ``at``) the tuple (rows: (n, len(at)) uint8 of the bytes at ``at``, at, the
    messages' starts in buf, length); else a list of bytes. Every record header must be the
    first's, byte for byte, but for its conn and time (which must be the index's); else
    Irregular (rosbags reads the rest)."""
    first = int(offset[0])
    head = _u32(buf, first)
    fields = _header_fields(buf, first + 4, first + 4 + head)
    if (fields.get("op", (0, b""))[1] != bytes([_OP_MSGDATA]) or len(fields["conn"][1]) != 4
            or len(fields["time"][1]) != 8 or offset.max() + 8 + head > len(buf)):
        raise Irregular("not a message data record")
    arr = np.frombuffer(buf, dtype=np.uint8)
    heads = np.lib.stride_tricks.sliding_window_view(arr, head + 8)[offset]
    conn_at, time_at = fields["conn"][0] - first, fields["time"][0] - first
    free = np.ones(head + 8, dtype=bool)
    free[conn_at:conn_at + 4] = free[time_at:time_at + 8] = free[head + 4:] = False
    if ((heads[:, :4].copy().view("<u4")[:, 0] != head).any()
            or (heads[:, free] != heads[0, free]).any()
            or (heads[:, conn_at:conn_at + 4].copy().view("<u4")[:, 0] != conn).any()
            or (heads[:, time_at:time_at + 8].copy().view("<u4") != np.column_stack(
                [sec, nsec])).any()):
        raise Irregular("record headers differ")
    lengths = heads[:, head + 4:].copy().view("<u4")[:, 0].astype(np.int64)
    starts = offset + 8 + head
    if (starts + lengths > len(buf)).any():
        raise Irregular("a message runs past its chunk")
    if (lengths == lengths[0]).all():
        length = int(lengths[0])
        rows = np.lib.stride_tricks.sliding_window_view(arr, length)[starts]
        at = None if narrow is None else narrow(rows[0].tobytes())
        if at is not None and len(at) and at[0] >= 0 and at[-1] < length:
            runs = np.split(at, np.flatnonzero(np.diff(at) != 1) + 1)     # contiguous ranges
            return np.hstack([rows[:, r[0]:r[-1] + 1] for r in runs]), at, starts, length
        return rows
    return [bytes(buf[s:s + n]) for s, n in zip(starts.tolist(), lengths.tolist())]


def batches(path: Path, index: dict, plan: dict, chunk: int, ahead: int = 0, narrow=None):
    """Yield (receive times, raw messages) of the topic, ``chunk`` messages at a time.

    In rosbags' order (``plan``, from message_order): when the messages are of one length, an
    (n, length) uint8 array, or (with ``narrow``) a bag_layout.Gathered of only the bytes it
    names; else a list of bytes. Each chunk of the bag is decompressed when its messages are
    reached (the last one kept, as rosbags keeps it), or ahead of them.

    Parameters
    ----------
    path : pathlib.Path
        The bag.
    index : dict
        Its index, as read_index reads it.
    plan : dict
        The topic's messages, as message_order orders them.
    chunk : int
        Messages per batch yielded.
    ahead : int, default 0
        Compressed chunks decompressed ahead of their messages, in a pool of threads (bz2 and
        lz4 release the GIL): at most ``ahead`` decompressed chunks waiting besides the one
        read. 0: each chunk decompressed when reached, in this thread.
    narrow : callable, optional
        narrow(message) -> the offsets (ascending) of the bytes to gather of every message of a
        chunk's block of one length (the first message given in full), or None: the messages
        gathered in full.

    Yields
    ------
    (numpy.ndarray, numpy.ndarray or bag_layout.Gathered or list of bytes)
        int64 receive times (ns) and the raw messages of a batch: a Gathered when every chunk
        of the batch gave the same offsets and length.

    Raises
    ------
    ValueError
        ``ahead`` negative.
    Irregular
        A chunk of a compression not read here, or message records it does not read (rosbags
        reads the rest).
    """
    import bz2
    import mmap
    from collections import deque
    if ahead < 0:
        raise ValueError(f"ahead must be 0 or more, got {ahead}")
    decompress = {"none": None, "bz2": bz2.decompress}
    try:
        import lz4.frame
        decompress["lz4"] = lz4.frame.decompress
    except ImportError:                      # lz4 bags then read by rosbags
        pass
    ks = plan["chunk"] if len(plan["time"]) else np.zeros(0, np.int64)
    # the chunks in the order their messages are reached (one visit a run of messages)
    visits = ks[np.flatnonzero(np.diff(ks, prepend=-1) != 0)].tolist()
    with open(path, "rb") as f, mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ) as buf, \
            ExitStack() as stack:

        def data_of(k):                      # a chunk's data, decompressed
            compression, start, length, _ = index["chunks"][k]
            if compression not in decompress:
                raise Irregular(f"compression {compression!r}")
            data = buf[start:start + length]
            return data if decompress[compression] is None else decompress[compression](data)

        pool = None
        if ahead and any(index["chunks"][k][0] != "none" for k in set(visits)):
            from concurrent.futures import ThreadPoolExecutor
            pool = ThreadPoolExecutor(min(ahead, os.cpu_count() or 1))
            stack.callback(pool.shutdown, wait=True, cancel_futures=True)
        waiting, later = deque(), iter(visits)

        def reached(k):                      # chunk k's data, the look-ahead topped up
            if pool is None:
                return data_of(k)
            while len(waiting) <= ahead and (n := next(later, None)) is not None:
                waiting.append((n, pool.submit(data_of, n)))
            n, future = waiting.popleft()
            assert n == k, (n, k)            # the chunks are reached as visits lists them
            return future.result()

        cached = (None, None)

        def messages(k, sel):
            nonlocal cached
            if cached[0] != k:
                cached = (None, None)
                data = reached(k)
                mine = plan["of_chunk"][k]
                cached = (k, (mine, data, _messages(data, *(plan[x][mine] for x in (
                    "sec", "nsec", "offset", "conn")), narrow)))
            mine, data, rows = cached[1]
            ix = np.searchsorted(mine, sel)
            if isinstance(rows, tuple):          # gathered at offsets: (rows, at, starts, length)
                return rows[0][ix], rows[1], data, rows[2][ix], rows[3]
            return rows[ix] if isinstance(rows, np.ndarray) else [rows[i] for i in ix.tolist()]

        n = len(plan["time"])
        for lo in range(0, n, chunk):
            ks = plan["chunk"][lo:lo + chunk]
            cuts = np.flatnonzero(np.diff(ks)) + 1
            parts = [messages(int(ks[a]), np.arange(lo + a, lo + b)) for a, b in
                     zip([0, *cuts.tolist()], [*cuts.tolist(), len(ks)])]
            yield plan["time"][lo:lo + chunk], _joined(parts)


def _full(part) -> list:
    """The messages of a part of a batch, in full, as bytes."""
    if isinstance(part, tuple):              # (rows, at, chunk data, starts, length)
        _, _, data, starts, length = part
        return [bytes(data[s:s + length]) for s in starts.tolist()]
    return [r.tobytes() if isinstance(r, np.ndarray) else r for r in part]


def _joined(parts: list):
    """The parts of a batch (one a chunk) as one: an (n, length) array when all are, a Gathered
    when all are gathered at the same offsets of messages of the same length, else bytes."""
    if all(isinstance(p, np.ndarray) for p in parts) and len({p.shape[1] for p in parts}) == 1:
        return parts[0] if len(parts) == 1 else np.concatenate(parts)
    if all(isinstance(p, tuple) for p in parts) and len({(p[4], p[1].tobytes())
                                                         for p in parts}) == 1:
        first, last = parts[0], parts[-1]
        ends = tuple(bytes(p[2][s:s + p[4]]) for p, s in ((first, int(first[3][0])),
                                                          (last, int(last[3][-1]))))
        rows = parts[0][0] if len(parts) == 1 else np.concatenate([p[0] for p in parts])
        return Gathered(rows, first[1], ends, lambda: [m for p in parts for m in _full(p)])
    return [m for p in parts for m in _full(p)]
