"""The byte layout of raw sensor_msgs/Imu messages: a block of one length read as one array.

The factory takes the raw messages a chunk at a time (from rosbags, from a .db3 file, or
gathered from a ROS 1 bag's chunks). A sensor_msgs/Imu message has one field of variable
length, header.frame_id, so messages of one length share one layout: imu_block stacks the chunk
into an (n, length) byte array (or takes the array gathered: a ROS 1 chunk's messages whole, a
.db3 file's only the bytes imu_block reads, with the block's first and last message in full)
and reads the stamp and angular_velocity columns at the offsets message_layout computes from
the serialisation's rules (ROS 1: fields back to back; ROS 2: CDR, each field aligned to its
size after the 4-byte encapsulation header) and the bag's own field definitions (so a ROS 1
Header with or without its seq), checked bit for bit against rosbags' deserialisation of the
chunk's first and last message. A chunk is read message by message with rosbags'
deserialisation instead (the same values) when its messages differ in length, in frame_id
length or in CDR header, when it is big-endian CDR, when the layout does not come to the
message's length, when the check fails, or when a connection of the topic is of another type.

API
---
IMU_MSGTYPE, BAG_AXES
    The message type read, and the columns a bag gives (angular_velocity.x/y/z, rad/s).
Irregular
    A bag, a chunk or a block the direct readers leave to rosbags' reading.
Gathered
    A block of messages of one length of which only the bytes imu_block reads were gathered.
message_layout
    The byte offsets of a raw message's fixed-size fields, by the serialisation's rules.
imu_block
    Stamps and angular velocity of raw Imu messages of one layout, read as one array.
imu_layout, imu_bytes
    The layout of one raw Imu message, and the offsets of the bytes imu_block reads of it.
"""

from __future__ import annotations

import numpy as np

__all__ = ["IMU_MSGTYPE", "BAG_AXES", "Irregular", "Gathered", "message_layout", "imu_block",
           "imu_layout", "imu_bytes"]

IMU_MSGTYPE = "sensor_msgs/msg/Imu"
BAG_AXES = ("angular_velocity.x", "angular_velocity.y", "angular_velocity.z")


class Irregular(Exception):
    """A bag, a chunk of one or a block of messages that the direct readers leave to rosbags."""


class Gathered:
    """A block of raw messages of one length of which only some bytes were gathered.

    Parameters
    ----------
    rows : numpy.ndarray of uint8, shape (n, k)
        The bytes at ``at`` of each message.
    at : numpy.ndarray of int, shape (k,)
        Their offsets in a message (ascending).
    ends : (bytes, bytes)
        The first and the last message in full (imu_block's layout and check).
    messages : callable
        messages() -> list of the n messages in full (read one by one then).
    """

    def __init__(self, rows: np.ndarray, at: np.ndarray, ends: tuple, messages) -> None:
        self.rows, self.at, self.ends, self._messages = rows, at, ends, messages

    def __len__(self) -> int:
        return len(self.rows)

    def messages(self) -> list:
        """The block's messages in full, as bytes."""
        return self._messages()


# the byte width of each fixed-size base type of a message definition (ROS 1 and ROS 2 names)
_BASE_DTYPES = {"bool": "u1", "byte": "u1", "char": "u1", "octet": "u1", "uint8": "u1",
                "int8": "i1", "uint16": "u2", "int16": "i2", "uint32": "u4", "int32": "i4",
                "uint64": "u8", "int64": "i8", "float32": "f4", "float64": "f8"}
_CDR_LE = b"\x00\x01"                # the CDR encapsulation header's little-endian kind


def message_layout(raw, fielddefs: dict, msgtype: str, cdr: bool) -> tuple[dict, list, int] | None:
    """Where the fixed-size fields of one raw message lie, by the serialisation's layout rules.

    ROS 1: fields back to back, little-endian, a string is its uint32 length and its bytes.
    ROS 2 (CDR): a 4-byte encapsulation header, then each field aligned to its own size
    (relative to the end of that header), a string is its uint32 length (its NUL counted), its
    bytes and its NUL. Other messages of the same type and the same string lengths have the same
    layout.

    Parameters
    ----------
    raw : bytes
        One serialised message (its strings' lengths are read from it).
    fielddefs : dict
        rosbags' field definitions of the bag's types (``typestore.fielddefs``).
    msgtype : str
    cdr : bool
        ROS 2's CDR (True) or ROS 1's serialisation.

    Returns
    -------
    (offsets, string_offsets, length) or None
        offsets: {dotted field name: (byte offset, numpy dtype)} of every fixed-size field;
        string_offsets: the byte offsets of the strings' lengths; length: the message's length
        by the layout. None for a type with a sequence or an array of strings, or a string
        that runs past the message, or a big-endian CDR message.

    Examples
    --------
    >>> from rosbags.typesys import Stores, get_typestore
    >>> store = get_typestore(Stores.ROS2_HUMBLE)
    >>> T = store.types
    >>> msg = T["std_msgs/msg/Header"](stamp=T["builtin_interfaces/msg/Time"](sec=7, nanosec=9),
    ...                                frame_id="imu")
    >>> raw = store.serialize_cdr(msg, "std_msgs/msg/Header")
    >>> offsets, strings, length = message_layout(raw, store.fielddefs, "std_msgs/msg/Header",
    ...                                           True)
    >>> offsets["stamp.sec"][0], offsets["stamp.nanosec"][0], strings, length == len(raw)
    (4, 8, [12], True)
    """
    from rosbags.interfaces import Nodetype
    if cdr and bytes(raw[:2]) != _CDR_LE:
        return None
    start = 4 if cdr else 0
    offsets, strings, pos = {}, [], start

    def align(pos, size):
        return start + -(-(pos - start) // size) * size if cdr else pos

    def walk(name, prefix):
        nonlocal pos
        for field, (node, detail) in fielddefs[name][1]:
            if node == Nodetype.NAME:
                if not walk(detail, f"{prefix}{field}."):
                    return False
                continue
            count = 1
            if node == Nodetype.ARRAY:
                (node, detail), count = detail
            if node != Nodetype.BASE:
                return False                 # a sequence, an array of structs
            if detail[0] == "string":
                if count != 1:
                    return False             # an array of strings
                pos = align(pos, 4)
                if pos + 4 > len(raw):
                    return False
                strings.append(pos)
                pos += 4 + int.from_bytes(raw[pos:pos + 4], "little")
                continue
            if detail[0] not in _BASE_DTYPES:
                return False                 # a type of no fixed size (wstring)
            dtype = np.dtype("<" + _BASE_DTYPES[detail[0]])
            pos = align(pos, dtype.itemsize)
            if count == 1:
                offsets[prefix + field] = (pos, dtype)
            pos += count * dtype.itemsize
        return True

    return (offsets, strings, pos) if walk(msgtype, "") and pos <= len(raw) else None


def imu_block(raws, fielddefs: dict, cdr: bool, deserialize, at=None, ends=None) -> tuple | None:
    """Header stamps and angular velocity of raw sensor_msgs/Imu messages, read as one array.

    The messages are stacked into one (n, length) byte array and the fields read at the offsets
    message_layout finds in the first; checked against the first and the last message as
    ``deserialize`` reads them (bit for bit).

    Parameters
    ----------
    raws : sequence of bytes, length n, or numpy.ndarray of uint8, shape (n, length)
        Serialised sensor_msgs/Imu messages, or messages of one length already stacked (as the
        ROS 1 reader gathers them from a chunk).
    fielddefs : dict
        rosbags' field definitions of the bag's types (``typestore.fielddefs``).
    cdr : bool
        ROS 2's CDR (True) or ROS 1's serialisation.
    deserialize : callable
        deserialize(raw) -> the message object (rosbags'), for the check.
    at : numpy.ndarray of int, shape (k,), optional
        Given, ``raws`` is an (n, k) uint8 array of only the bytes at these offsets of each
        message (ascending; as the ROS 2 sqlite reader gathers them: at least those read)
        and ``ends`` is needed.
    ends : (bytes, bytes), optional
        With ``at``: the first and the last message in full, for the layout and the check (their
        bytes at ``at`` must be the first and the last row).

    Returns
    -------
    (stamp_ns, angular_velocity) or None
        int64 of shape (n,) (header stamp sec * 1e9 + nanosec) and float64 of shape (n, 3)
        (x, y, z); None when the messages do not share one layout (lengths, string lengths or
        CDR headers that differ, a layout that is not the message's length) or when the check
        fails: read them one by one then.

    Examples
    --------
    >>> from rosbags.typesys import Stores, get_typestore
    >>> store = get_typestore(Stores.ROS2_HUMBLE)
    >>> T = store.types
    >>> def imu(sec, wx):
    ...     stamp = T["builtin_interfaces/msg/Time"](sec=sec, nanosec=5)
    ...     vec = T["geometry_msgs/msg/Vector3"]
    ...     return store.serialize_cdr(T[IMU_MSGTYPE](
    ...         header=T["std_msgs/msg/Header"](stamp=stamp, frame_id="imu"),
    ...         orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
    ...         orientation_covariance=np.zeros(9), angular_velocity=vec(x=wx, y=0.0, z=0.0),
    ...         angular_velocity_covariance=np.zeros(9),
    ...         linear_acceleration=vec(x=0.0, y=0.0, z=9.8),
    ...         linear_acceleration_covariance=np.zeros(9)), IMU_MSGTYPE)
    >>> t, w = imu_block([imu(1, 0.5), imu(2, 0.25)], store.fielddefs, True,
    ...                  lambda raw: store.deserialize_cdr(raw, IMU_MSGTYPE))
    >>> t.tolist(), w[:, 0].tolist()
    ([1000000005, 2000000005], [0.5, 0.25])
    """
    stacked = isinstance(raws, np.ndarray)
    n = len(raws)
    if at is None:
        ends = [raws[k].tobytes() if stacked else raws[k] for k in (0, n - 1)]
    layout = imu_layout(ends[0], fielddefs, cdr)
    if layout is None:
        return None
    offsets, same, length = layout
    if at is None:
        at = np.arange(length)
        if not stacked and set(map(len, raws)) != {length} or stacked and raws.shape[1] != length:
            return None
    elif len(ends[1]) != length or any((np.frombuffer(e, dtype=np.uint8)[at] != raws[k]).any()
                                       for e, k in zip(ends, (0, n - 1))):
        return None
    rows = raws if stacked else np.frombuffer(b"".join(raws), dtype=np.uint8).reshape(n, length)

    def part(o, size):                       # the rows' bytes o:o + size, where they were gathered
        k = int(np.searchsorted(at, o))
        if not np.array_equal(at[k:k + size], np.arange(o, o + size)):
            raise Irregular(f"bytes {o}:{o + size} not gathered")
        return rows[:, k:k + size]

    def column(field):
        o, dtype = offsets[field]
        return np.ascontiguousarray(part(o, dtype.itemsize)).view(dtype)[:, 0]

    try:
        if any((b != b[0]).any() for b in (part(o, size) for o, size in same)):
            return None                      # CDR headers or string lengths that differ
        sec, nanosec = (column(f).astype(np.int64) for f in _IMU_FIELDS[:2])
        w = np.column_stack([column(f) for f in BAG_AXES]).astype(np.float64)
    except Irregular:
        return None
    t = sec * 1_000_000_000 + nanosec
    for k, raw in zip((0, n - 1), ends):     # the check: rosbags' reading of the first, the last
        m = deserialize(raw)
        v = m.angular_velocity
        if (m.header.stamp.sec, m.header.stamp.nanosec) != (sec[k], nanosec[k]) or \
                np.array([v.x, v.y, v.z], dtype=np.float64).tobytes() != w[k].tobytes():
            return None
    return t, w


_IMU_FIELDS = ("header.stamp.sec", "header.stamp.nanosec") + BAG_AXES


def imu_layout(raw, fielddefs: dict, cdr: bool) -> tuple | None:
    """({field: (offset, dtype)} of _IMU_FIELDS, [(offset, size)] of the bytes every message of
    the layout must share (the CDR header, the strings' lengths), length) of the layout of one
    raw sensor_msgs/Imu message; None when message_layout finds none, the fields are not all
    there or the layout does not come to the message's length."""
    layout = message_layout(raw, fielddefs, IMU_MSGTYPE, cdr)
    if layout is None or layout[2] != len(raw) or any(f not in layout[0] for f in _IMU_FIELDS):
        return None
    offsets, strings, length = layout
    same = ([(0, 4)] if cdr else []) + [(o, 4) for o in strings]
    return {f: offsets[f] for f in _IMU_FIELDS}, same, length


def imu_bytes(layout) -> np.ndarray:
    """The offsets (ascending) of the bytes imu_block reads of a message of ``layout`` (as
    imu_layout gives it)."""
    offsets, same, _ = layout
    spans = [(o, dtype.itemsize) for o, dtype in offsets.values()] + same
    return np.unique(np.concatenate([np.arange(o, o + size) for o, size in spans]))
