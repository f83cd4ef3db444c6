"""ROS bags as a recording's source: sensor_msgs/Imu messages, with rosbags or directly.

ROS 1 ``.bag`` files and ROS 2 bag directories (or their ``.db3`` / ``.mcap`` file):

    ``sensor_msgs/Imu`` messages read with the ``rosbags`` package (no ROS installation); the
    axes are angular_velocity.x/y/z in rad/s (the message definition's unit), the time is the
    header stamp (the bag's receive time when the stamps are all zero).

Reading the container
---------------------
A ROS 1 .bag is read without rosbags' reader: its index (the connection and chunk info records
at index_pos, each chunk's index data records) is parsed by recording.rosbag1_direct, the index
entries of the topic's connections put in rosbags' order with numpy (by receive time; ties by
the connection's place in the index section, as rosbags' heapq.merge of the connections'
indexes; then in index order, as its stable sort of each connection's index), each chunk
decompressed once when its messages are reached (none, bz2, lz4; compressed chunks _AHEAD = 2
ahead of them in a pool of threads, at most that many waiting) and its message data records
gathered at the index offsets: every record header checked to be the first's, byte for byte, but
for its conn and time (which must be the index entry's), then the messages, when of one length,
taken as one (n, length) byte array of which only the bytes imu_block reads are kept (a
bag_layout.Gathered: the batch's first and last message kept in full for imu_block's check).
The type definitions come from the topic's connection record (rosbags parses the message
definition, its MD5 sum checked), the stamps-all-zero question from the first 1000 messages
read so. rosbags' reader reads the bag instead when its index is not one this reader knows (not
v2.0, encrypted, unindexed, no chunk), when the topic's connections differ in type or
definition, or when the definition's MD5 sum differs; and reads the rest of it, from the message
reached, when a chunk's record headers are irregular or its compression is another. What
remains of the ROS 1 container's cost is the decompression (bz2 costs more than the reading;
lz4 little) and the gathering of each chunk's records.

A ROS 2 bag of one uncompressed sqlite3 .db3 file beside its metadata.yaml is opened without
rosbags (_ros2_direct), no scan of its messages: the topics, their types and message counts
from metadata.yaml (rosbags' own connections of such a bag), the topic's ids from the .db3's
topics table (matched to metadata.yaml's topic as rosbags matches them: name, type,
serialization format, QoS profiles, type hash), the types rosbags' ROS 2 Humble typestore's
(rosbags' default; when the bag carries its own definitions, which rosbags would read instead,
the bag's sensor_msgs/msg/Imu must have that store's RIHS01 hash), the first 1000 messages (are
the stamps all zero? read by the fast path; by rosbags' deserialisation when they are all zero
in ns) through the timestamp index. metadata.yaml's count is checked against the file's before
any message is yielded (the gathering counts them; a file read row by row is counted first): a
count not metadata.yaml's hands the bag to rosbags' reading (a miscount found later raises
ValueError). Any other ROS 2 bag (several .db3 files, a bare .db3 file, MCAP, compressed, a
schema older than 4, an Imu definition of another hash, a topic row rosbags would not match) is
opened by rosbags once in bag_source: the topics, the bag's type definitions (kept for the
reading), the first 1000 messages; the raw messages then come from rosbags' reader (MCAP,
compressed ROS 2 bags; the first factory call takes over bag_source's open reader, later calls
open their own), except for an uncompressed sqlite bag: its .db3 files (in the order rosbags
reads them, found through rosbags' storage objects) are read directly through apsw.

Either way each .db3 file's messages of the topic come in rosbags' order (by timestamp, ties in
row order). A file's messages of one length are gathered by one query, one scan of the table in
its own order: the count, the shortest and the longest message, the receive times and the row
ids as decimal text, and in one value the bytes imu_block reads of every message (the CDR
header, the stamp, the frame_id length and angular_velocity: 40 bytes of a 316-byte message,
substr ranges that group_concat concatenates in C); numpy parses them and orders them by
(receive time, row id) (not sorted again when already so), and each block's first and last
message are fetched in full by row id for imu_block's check. A file is read row by row instead
(one Python row a message) when its messages differ in length, its first message has no Imu
layout (big-endian CDR), the database is not UTF-8 (a blob's bytes are kept as text's only
then), its count is not the expected one, or what it gathers would pass 256 MiB (the bytes and
48 a message for its receive time and row id); a block of one length whose frame_id lengths or
CDR headers differ is read one by one from its messages fetched in full.

Measured on 3e5 sensor_msgs/Imu messages written by rosbags' writers (frame_id "imu"; ROS 1
chunks of rosbags' default 1 MiB), bag_source and its factory's whole read (chunks of 2**16),
best of 3, each beside the CSV reader's read of the same data (csv_source: header stamp and
three rates, 0.06-0.085 s) in the same process, the 2 cores shared with other work, before
(main) and after (this design), run twice: ROS 2 sqlite 0.37-0.38 s -> 0.19-0.20 s (5.1-5.25 ->
2.6-2.7 times the CSV read); ROS 1 uncompressed 0.175-0.184 s -> 0.148-0.164 s (2.2 -> 2.3-2.6,
its CSV read faster in the second run); lz4 0.174-0.177 s -> 0.146-0.149 s (2.7-2.8 -> 2.3-2.35);
bz2 1.12 s -> 0.63 s (13.7-15 -> 9.2-9.4; with the other core busy the look-ahead gains nothing:
1.05-1.07 s). 2 times the CSV read is not reached for bz2: decompressing its 103 chunks alone
takes 0.88-0.90 s in one thread (9.5-14.7 times the CSV read) and 0.50 s in two (5.2 times);
nor, here, for the others. What remains of the ROS 2 cost is the gathering query (0.13 s of
its 0.19 s: a bare scan of the table counting the topic's rows takes 0.045 s; its receive times
as text 0.017 s, its row ids 0.01 s, the lengths' min and max 0.02 s, the substr bytes 0.035 s;
folding the lengths into the row ids or the receive times into one text measured within the
noise), numpy's parse of the text (0.014 s) and imu_block (0.02 s). Not faster, so not used: an
ORDER BY in sqlite (group_concat(... ORDER BY timestamp, id), SQLite >= 3.44, or a subquery's)
sorts the rows there, measured no faster than the rows fetched one by one; hex() of the ranges,
decoded by bytes.fromhex, 0.17 s slower than their bytes; gathering a ROS 1 chunk's bytes
at the offsets imu_block reads directly (one fancy index a contiguous range) instead of its
whole messages, 0.03 s slower for 3e5.

The messages' bytes are read by recording.bag_layout (imu_block: a block of one layout as one
array), a ROS 1 bag's index and chunks by recording.rosbag1_direct.

API
---
bag_source
    The source (recording.sources.Source) of a bag's sensor_msgs/Imu topic.
"""

from __future__ import annotations

import functools
import weakref
from contextlib import ExitStack
from itertools import islice
from pathlib import Path

import numpy as np

from .bag_layout import (BAG_AXES, IMU_MSGTYPE, Gathered, Irregular, imu_block, imu_bytes,
                         imu_layout)
from .rosbag1_direct import batches, message_order, read_index
from .sources import Source

__all__ = ["bag_source"]



def bag_source(path: str, columns, topic, chunk: int) -> Source:
    """The source of a ROS bag's sensor_msgs/Imu topic: angular_velocity in rad/s, stamps in ns.

    Parameters
    ----------
    path : str
        A ROS 1 .bag file, a ROS 2 bag directory, or its .db3 / .mcap file.
    columns : sequence of str or None
        Among angular_velocity.x/y/z; default all three.
    topic : str or None
        The sensor_msgs/Imu topic; default the bag's only one.
    chunk : int
        Messages per chunk the factory reads.

    Returns
    -------
    Source
        Timed by the header stamps, or by the receive times when the stamps are all zero.

    Raises
    ------
    ValueError
        Naming the file: not a bag, no or several Imu topics, a topic that is not one, an empty
        topic, columns outside angular_velocity.x/y/z.

    Examples
    --------
    >>> import os, tempfile
    >>> path = os.path.join(tempfile.mkdtemp(), "log.csv")
    >>> _ = open(path, "w").write("t,x")
    >>> try:
    ...     bag_source(path, None, None, 100)
    ... except ValueError as e:
    ...     print(str(e).split(": ", 1)[1])
    cannot be read as a ROS bag (Unrecognized storage format '.csv')
    """
    from rosbags.highlevel import AnyReader, AnyReaderError
    bag = Path(path)
    if bag.suffix in (".db3", ".mcap") and (bag.parent / "metadata.yaml").exists():
        bag = bag.parent                     # a ROS 2 bag is its directory
    store = _humble()

    def reader():
        return AnyReader([bag], default_typestore=store)

    if columns is None:
        idx = [0, 1, 2]
    else:
        cols = [columns] if isinstance(columns, str) else list(columns)
        bad = [c for c in cols if c not in BAG_AXES]
        if bad or not cols:
            raise ValueError(f"{path}: columns of a bag are among {list(BAG_AXES)}, got {cols}")
        idx = [BAG_AXES.index(c) for c in cols]
    def chosen(imu):                         # the topic, among the bag's Imu topics
        if topic is None:
            if len(imu) != 1:
                raise ValueError(f"{path}: {len(imu)} topics of type sensor_msgs/Imu "
                                 f"({imu}); name one with topic=")
            return imu[0]
        if topic not in imu:
            raise ValueError(f"{path}: topic {topic!r} is not a sensor_msgs/Imu topic of "
                             f"the bag; those are {imu}")
        return topic

    handed = []                              # the reader opened here, for the first factory call
    ros1 = _ros1_direct(bag, chosen) if bag.suffix == ".bag" else None
    ros2 = _ros2_direct(bag, chosen, store) if ros1 is None and bag.is_dir() else None
    if ros1 is not None:                     # ROS 1: read directly, rosbags not opened
        topic, types, index, plan, stamps = ros1
        files, stamped, narrow = None, bool(stamps.any()), _narrowing(types)
    elif ros2 is not None:                   # ROS 2 sqlite: opened directly, rosbags not opened
        topic, files, first = ros2
        types = store
        stamped = _stamped(first, None, store.fielddefs, store.deserialize_cdr, True)
    else:
        try:
            with ExitStack() as stack:
                r = stack.enter_context(reader())
                topic = chosen(sorted({c.topic for c in r.connections
                                       if c.msgtype == IMU_MSGTYPE}))
                conns = [c for c in r.connections if c.topic == topic]
                first = list(islice(r.messages(connections=conns), 1000))
                stamped = (_stamped([raw for _, _, raw in first], [c.msgtype for c, _, _ in first],
                                    r.typestore.fielddefs, r.deserialize, r.is2)
                           if first else None)
                files = _sqlite_files(r, conns, topic)
                types = r.typestore              # the bag's types, kept past the closing
                if files is None and first:      # left open for the first factory call
                    handed.append(r)
                    stack.pop_all()
        except (AnyReaderError, OSError) as e:
            raise ValueError(f"{path}: cannot be read as a ROS bag ({e})") from None
        if not first:
            raise ValueError(f"{path}: topic {topic!r} holds no message")

    def arrays(received, raws, msgtypes, deserialize, cdr):
        """(t, x) of a chunk (msgtypes None: all Imu)."""
        block = _imu_columns(raws, msgtypes, types.fielddefs, deserialize, cdr)
        t = block[0] if stamped else np.asarray(received, dtype=np.int64)
        return t, block[1][:, idx]

    def factory():
        done = 0                                 # messages read directly
        if files is not None:                    # ROS 2 sqlite: the rows read directly
            try:
                for received, raws in _sqlite_rows(files, chunk, types.fielddefs):
                    t, x = arrays(received, raws, None, types.deserialize_cdr, True)
                    done += len(t)
                    yield t, x
                return
            except _Miscounted as e:             # metadata.yaml's count not the file's
                if done:
                    raise ValueError(f"{path}: {e}") from None
        if ros1 is not None:                     # ROS 1: the chunks read directly
            try:
                for received, raws in batches(bag, index, plan, chunk, _AHEAD, narrow):
                    t, x = arrays(received, raws, None, types.deserialize_ros1, False)
                    done += len(t)
                    yield t, x
                return
            except Irregular:                   # the rest read by rosbags, the same values
                pass
        with ExitStack() as stack:
            if handed:                           # the first call: bag_source's reader
                r = handed.pop()
                stack.callback(closer)           # closes it, once
            else:
                r = stack.enter_context(reader())
            conns = [c for c in r.connections if c.topic == topic]
            messages = islice(r.messages(connections=conns), done, None)
            while batch := list(islice(messages, chunk)):
                cs, received, raws = zip(*batch)
                yield arrays(received, raws, [c.msgtype for c in cs], r.deserialize, r.is2)

    # the handed reader is closed by the call that takes it, or when the factory is collected
    closer = weakref.finalize(factory, handed[0].close) if handed else None
    when = "header stamps" if stamped else "receive times (the header stamps are zero)"
    return Source(tuple(BAG_AXES[i] for i in idx), "rad/s",
                   "sensor_msgs/Imu defines angular_velocity in rad/s", None,
                   f"{topic} {when}", "ns", "ROS time stamps are in ns", factory,
                   f"{when} of topic {topic!r}")


@functools.cache
def _humble():
    """rosbags' ROS 2 Humble typestore, one for the process: its compiled deserialisers kept
    (a new one compiles sensor_msgs/Imu's again, some 15 ms); never registered into here."""
    from rosbags.typesys import Stores, get_typestore
    return get_typestore(Stores.ROS2_HUMBLE)


def _stamped(raws, msgtypes, fielddefs, deserialize, cdr) -> bool:
    """Whether any of the raw messages ``raws`` (their types ``msgtypes``; None: all Imu) has a
    header stamp not zero: read by the fast path (a stamp not zero in ns is a (sec, nanosec) not
    zero); when those are all zero, by rosbags' deserialisation (``deserialize(raw, msgtype)``)
    of every one (the question is of sec and nanosec)."""
    stamps = _imu_columns(raws, msgtypes, fielddefs, deserialize, cdr)[0]
    return bool(stamps.any()) or any(
        m.header.stamp.sec or m.header.stamp.nanosec for m in
        (deserialize(raw, m) for m, raw in zip(msgtypes or [IMU_MSGTYPE] * len(raws), raws)))


def _imu_columns(raws, msgtypes, fielddefs, deserialize, cdr) -> tuple:
    """(header stamps in ns, angular velocity) of a chunk of raw messages (msgtypes None: all
    Imu; raws a Gathered block, too): the fast path, or rosbags'
    deserialisation one by one."""
    def imu(raw):
        return deserialize(raw, IMU_MSGTYPE)
    if isinstance(raws, Gathered):
        block = imu_block(raws.rows, fielddefs, cdr, imu, raws.at, raws.ends)
        raws = raws.messages() if block is None else raws
    else:
        block = (imu_block(raws, fielddefs, cdr, imu)
                 if msgtypes is None or all(m == IMU_MSGTYPE for m in msgtypes) else None)
    if block is None:                        # one message at a time
        if isinstance(raws, np.ndarray):
            raws = [raw.tobytes() for raw in raws]
        msgs = [deserialize(raw, IMU_MSGTYPE if msgtypes is None else m)
                for m, raw in zip(msgtypes or raws, raws)]
        block = (np.array([m.header.stamp.sec * 1_000_000_000
                           + m.header.stamp.nanosec for m in msgs], dtype=np.int64),
                 np.array([(m.angular_velocity.x, m.angular_velocity.y,
                            m.angular_velocity.z) for m in msgs], dtype=float).reshape(-1, 3))
    return block


# ---------------------------------------------------------------------------------------------
# ROS 2 sqlite: the topic's rows read directly, in rosbags' order


def _sqlite_files(r, conns, topic) -> list | None:
    """[(.db3 file, topic ids, message count, True: the count is sqlite's)] of an open AnyReader's sqlite storage, in the
    order rosbags reads its files; None (rosbags reads the messages then) for a ROS 1 bag, an
    MCAP or compressed bag, a topic of another type in a file, or counts that do not agree with
    rosbags' connections. Reads rosbags' storage objects (``storage``, ``storages``, ``path``,
    ``connections``; rosbags is pinned, and the tests check this path is taken)."""
    from rosbags.rosbag2.storage_sqlite3 import Sqlite3Reader
    if not r.is2 or len(r.readers) != 1 or r.readers[0].compression_mode:
        return None
    storage = r.readers[0].storage
    storages = getattr(storage, "storages", [storage])
    if not storages or not all(isinstance(s, Sqlite3Reader) for s in storages):
        return None
    files, count = [], 0
    for s in storages:
        mine = [c for c in s.connections if c.topic == topic]
        if any(c.msgtype != IMU_MSGTYPE or c.ext.serialization_format != "cdr" for c in mine):
            return None
        files.append((Path(s.path).absolute(), tuple(c.id for c in mine),
                      sum(c.msgcount for c in mine), True))
        count += files[-1][2]
    if any(c.msgtype != IMU_MSGTYPE for c in conns) or count != sum(c.msgcount for c in conns):
        return None
    return files


def _sqlite_rows(files, chunk: int, fielddefs: dict):
    """Yield (receive times, raw messages) of the topic, up to ``chunk`` rows at a time: each
    file's rows by timestamp, ties in row order (rosbags' ORDER BY timestamp, as the timestamp
    index holds them), the files one after another (as rosbags reads them). Through apsw, the
    sqlite binding rosbags itself reads with (opened as it does: read-only, immutable). A file
    whose messages _sqlite_gathered takes yields Gathered blocks; any other its rows, a few
    thousand per fetch (fewer live row tuples for the garbage collector). A file whose count is
    metadata.yaml's (not checked: sqlite's) is counted before its rows are yielded: by the
    gathering, or (read row by row) by a count of its rows; a count not metadata.yaml's raises
    _Miscounted."""
    import apsw
    for file, ids, count, checked in files:
        if not ids:
            continue
        con = apsw.Connection(file.as_uri() + "?immutable=1",
                              flags=apsw.SQLITE_OPEN_READONLY | apsw.SQLITE_OPEN_URI)
        mine = f"topic_id IN ({','.join('?' * len(ids))})"
        try:
            gathered = _sqlite_gathered(con, mine, ids, count, fielddefs)
            if gathered is not None:
                received, rowids, rows, at = gathered
                for lo in range(0, len(rowids), chunk):
                    yield received[lo:lo + chunk], _gathered(con, rowids[lo:lo + chunk],
                                                             rows[lo:lo + chunk], at)
                continue
            held = (count if checked else
                    con.execute(f"SELECT count(*) FROM messages WHERE {mine}", ids).fetchone()[0])
            if held != count:
                raise _Miscounted(f"metadata.yaml counts {count} messages of the topic, "
                                  f"{file.name} holds {held}")
            rows = con.execute(f"SELECT timestamp, data FROM messages WHERE {mine} "
                               f"ORDER BY timestamp, id", ids)
            while True:
                received, raws = [], []
                while len(raws) < chunk and (part := list(islice(rows, min(4096, chunk -
                                                                           len(raws))))):
                    t, r = zip(*part)
                    received += t
                    raws += r
                if not raws:
                    break
                yield received, raws
        finally:
            con.close()


class _Miscounted(Exception):
    """A .db3 file holds another count of the topic's messages than its bag's metadata.yaml."""


def _ros2_direct(bag: Path, chosen, store):
    """(topic, [(.db3 file, topic ids, metadata.yaml's message count, False)], raw data of the
    first 1000 messages in rosbags' order) of a plain ROS 2 sqlite bag directory, opened without
    rosbags (no scan of its messages); ``chosen(imu topics)`` names the topic (or raises
    ValueError), ``store`` is the typestore rosbags defaults to (ROS 2 Humble's).

    What rosbags' opening gives, read where it lies without a scan: the topics, their types and
    message counts from metadata.yaml (rosbags' own connections), the .db3 file's topic ids from
    its topics table (matched to them as rosbags matches: name, type, serialization format,
    QoS profiles, digest), the first messages through the timestamp index. The types are
    ``store``'s: the bag's own definitions (which rosbags would read instead) must give
    sensor_msgs/msg/Imu the RIHS01 hash of ``store``'s. None (rosbags opens the bag) for
    anything else: not one uncompressed sqlite3 file, a metadata.yaml rosbags would refuse or
    that is not read, a database schema or a topic row not as above, a definition of the Imu
    type of another hash or of no known encoding, a topic of another type too."""
    import apsw
    from pathlib import PurePath

    from rosbags.rosbag2 import ReaderError
    from rosbags.rosbag2.metadata import parse_qos
    from rosbags.rosbag2.reader import YAML     # the loader rosbags reads metadata.yaml with
    try:
        info = YAML(typ="safe").load((bag / "metadata.yaml").read_text())[
            "rosbag2_bagfile_information"]
        paths = info["relative_file_paths"]
        mode = info.get("compression_mode") or ""
        if (info["version"] > 9 or info["storage_identifier"] != "sqlite3" or len(paths) != 1
                or mode.lower() not in ("", "none")):
            return None
        topics = [(x["topic_metadata"], int(x["message_count"]))
                  for x in info["topics_with_message_count"]]
        if any(m["serialization_format"] != "cdr" for m, _ in topics):
            return None
        file = (bag / PurePath(paths[0]).name).absolute()
        imu = sorted({m["name"] for m, _ in topics if m["type"] == IMU_MSGTYPE})
        qos = {id(m): parse_qos(m.get("offered_qos_profiles", [])) for m, _ in topics}
    except Exception:                        # a metadata.yaml rosbags reports on, or refuses
        return None
    if file.suffix != ".db3" or not file.is_file():
        return None
    topic = chosen(imu)
    mine = [(m, n) for m, n in topics if m["name"] == topic]
    if any(m["type"] != IMU_MSGTYPE for m, _ in mine):
        return None
    digest = store.hash_rihs01(IMU_MSGTYPE)
    try:
        con = apsw.Connection(file.as_uri() + "?immutable=1",
                              flags=apsw.SQLITE_OPEN_READONLY | apsw.SQLITE_OPEN_URI)
    except apsw.Error:
        return None
    try:
        tables = {name for name, in con.execute(
            "SELECT name FROM sqlite_master WHERE type = 'table'")}
        if not {"messages", "topics", "schema"} <= tables:
            return None
        schema = (con.execute("SELECT schema_version FROM schema").fetchone() or (-1,))[0]
        if schema < 4 or "message_definitions" not in tables:
            return None                      # older schemas: rosbags' opening
        defs = {}
        for name, encoding, known in con.execute(
                "SELECT topic_type, encoding, type_description_hash FROM message_definitions "
                "ORDER BY id"):
            defs.setdefault(name, (encoding, known))
        defined = {m["type"] for m, _ in topics} & set(defs)
        if any(defs[t][0] not in ("ros2msg", "ros2idl") for t in defined):
            return None
        if defined and (defs.get(IMU_MSGTYPE, (None, None))[1] != digest or any(
                m.get("type_description_hash", "") not in ("", digest) for m, _ in mine)):
            return None                      # the bag's Imu may not be store's
        ids = []
        for cid, name, msgtype, fmt, profiles, known in con.execute(
                "SELECT id, name, type, serialization_format, offered_qos_profiles, "
                "type_description_hash FROM topics WHERE name = ?", (topic,)):
            if msgtype != IMU_MSGTYPE or fmt != "cdr" or not any(
                    qos[id(m)] == parse_qos(profiles) and (
                        not known or not m.get("type_description_hash")
                        or known == m["type_description_hash"]) for m, _ in mine):
                return None                  # a row rosbags would not match to the topic
            ids.append(cid)
        if not ids:
            return None
        first = [raw for raw, in con.execute(
            f"SELECT data FROM messages WHERE topic_id IN ({','.join('?' * len(ids))}) "
            "ORDER BY timestamp, id LIMIT 1000", ids)]
    except (apsw.Error, ReaderError, ValueError, TypeError, KeyError):
        return None                          # a database or QoS profile rosbags reports on
    finally:
        con.close()
    if not first:
        raise ValueError(f"{bag}: topic {topic!r} holds no message")
    return topic, [(file, tuple(ids), sum(n for _, n in mine), False)], first


# the most bytes _sqlite_gathered holds of one file (a message's gathered bytes and 48 for its
# receive time and row id, as text and as int64); a bigger file is read row by row
_GATHER_BYTES = 1 << 28


def _sqlite_gathered(con, mine: str, ids, count: int, fielddefs: dict):
    """(receive times, row ids, gathered bytes, at) of a .db3 file's messages of the topic (the
    rows ``mine`` selects, ``count`` of them by rosbags) in rosbags' order: of every message
    the bytes imu_block reads (``at``: their offsets), sqlite concatenating them in C into ONE
    value. None (the file is read row by row) for no message, a first message of no Imu layout,
    a database not in UTF-8, more than _GATHER_BYTES, a count not rosbags', messages of several
    lengths, values that do not parse.

    The layout from the first row; then one scan of the table in its own order, aggregates over
    the same rows: the count, the shortest and the longest message, the receive times and the
    row ids as decimal text, each message's substr ranges concatenated (``||`` and group_concat
    keep a blob's bytes as text's in a UTF-8 database; the length is checked here, the first
    and last message of each block against the messages in full by imu_block); then ordered by
    (receive time, row id) with numpy, as rosbags' ORDER BY timestamp through its index. An
    ORDER BY in sqlite (in the aggregate or in a subquery) sorts every row there: measured
    slower than the rows fetched one by one."""
    import warnings
    first = con.execute(f"SELECT data FROM messages WHERE {mine} LIMIT 1", ids).fetchone()
    if first is None or con.execute("PRAGMA encoding").fetchone()[0] != "UTF-8":
        return None
    layout = imu_layout(first[0], fielddefs, True)
    if layout is None:
        return None
    at = imu_bytes(layout)
    if count * (len(at) + 48) > _GATHER_BYTES:
        return None
    runs = np.split(at, np.flatnonzero(np.diff(at) != 1) + 1)
    parts = " || ".join(f"substr(data, {r[0] + 1}, {len(r)})" for r in runs)   # 1-based
    n, shortest, longest, received, rowids, blob = con.execute(
        f"SELECT count(*), min(length(data)), max(length(data)), group_concat(timestamp, ','), "
        f"group_concat(id, ','), CAST(group_concat({parts}, '') AS BLOB) FROM messages "
        f"WHERE {mine}", ids).fetchone()
    if n != count or shortest != longest or longest != layout[2]:
        return None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")   # numpy warns of text it does not parse
            received, rowids = (np.fromstring(x, dtype=np.int64, sep=",")
                                for x in (received, rowids))
    except (ValueError, DeprecationWarning, TypeError):
        return None
    if len(received) != n or len(rowids) != n or len(blob) != n * len(at):
        return None
    rows = np.frombuffer(blob, dtype=np.uint8).reshape(n, len(at))
    dt, di = np.diff(received), np.diff(rowids)
    if ((dt > 0) | (dt == 0) & (di > 0)).all():
        return received, rowids, rows, at        # already in (receive time, row id) order
    order = np.lexsort((rowids, received))
    return received[order], rowids[order], rows[order], at


def _gathered(con, rowids, rows, at) -> Gathered:
    """A block of a .db3 file's messages as _sqlite_gathered gathers them: ``rows`` (n, k) uint8,
    the bytes at ``at`` of each; its first and last message fetched in full (by row id), all of
    them when read one by one."""
    def data(rowid) -> bytes:
        return con.execute("SELECT data FROM messages WHERE id = ?", (int(rowid),)).fetchone()[0]
    return Gathered(rows, at, (data(rowids[0]), data(rowids[-1])),
                    lambda: [data(r) for r in rowids.tolist()])


def _narrowing(types):
    """narrow(raw) -> the offsets of the bytes imu_block reads of a ROS 1 message of raw's layout
    (by ``types``' field definitions), or None: what batches gathers of a chunk's messages."""
    last = [None, None]                      # (length, its string lengths' bytes), offsets

    def narrow(raw):
        if last[0] is not None and last[0][0] == len(raw) and all(
                raw[o:o + 4] == v for o, v in last[0][1]):
            return last[1]                   # the same string lengths: the same layout
        layout = imu_layout(raw, types.fielddefs, False)
        if layout is None:
            return None
        last[:] = (len(raw), [(o, raw[o:o + 4]) for o, _ in layout[1]]), imu_bytes(layout)
        return last[1]
    return narrow


# compressed chunks of a ROS 1 bag decompressed ahead, in threads (bz2 costs some 9 times the
# CSV read of the same data; two threads on two cores nearly halve it)
_AHEAD = 2


def _ros1_direct(bag: Path, chosen):
    """(topic, typestore, index, plan, stamps of the first 1000 messages) of a ROS 1 bag read
    directly; ``chosen(imu topics)`` names the topic (or raises ValueError). None when rosbags
    should read the bag: anything read_index leaves to it, a connection of the topic of
    another type or definition, a definition rosbags' MD5 sum does not confirm, a first
    chunk that is not regular."""
    from rosbags.rosbag1.reader import normalize
    from rosbags.typesys import Stores, get_typestore, get_types_from_msg
    from rosbags.typesys.msg import normalize_msgtype
    try:
        index = read_index(bag)
        conns = [(c, normalize(t), normalize_msgtype(inner["type"]), inner)
                 for c, t, inner in index["connections"]]
    except (Irregular, OSError, KeyError, UnicodeDecodeError):
        return None
    topic = chosen(sorted({t for _, t, m, _ in conns if m == IMU_MSGTYPE}))
    mine = [c for c in conns if c[1] == topic]
    defs = {(m, inner.get("message_definition"), inner.get("md5sum")) for _, _, m, inner in mine}
    if len(defs) != 1:
        return None
    (_, msgdef, md5), = defs
    types = get_typestore(Stores.EMPTY)
    try:
        types.register(get_types_from_msg(msgdef, IMU_MSGTYPE))
        if types.generate_msgdef(IMU_MSGTYPE)[1] != md5:
            return None
        plan = message_order(index, [c for c, *_ in mine])
        head = next(batches(bag, index, plan, 1000, 0, _narrowing(types)), (None, None))[1]
        stamps = (None if head is None else
                  _imu_columns(head, None, types.fielddefs, types.deserialize_ros1, False)[0])
    except Exception:                        # Irregular, a definition rosbags refuses
        return None
    if stamps is None:
        raise ValueError(f"{bag}: topic {topic!r} holds no message")
    return topic, types, index, plan, stamps


