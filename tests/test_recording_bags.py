"""Tests of gyro_attitude.recording.bags: ROS 1 and ROS 2 bags' sensor_msgs/Imu topics as sources.

Every bag is written by the test itself (tmp_path) with rosbags' own writers; expected values are
worked by hand in the comments.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from gyro_attitude.recording import open_recording
from gyro_attitude.recording import bag_layout, bags, rosbag1_direct
from gyro_attitude.recording.bag_layout import imu_block
from gyro_attitude.recording.bags import bag_source


# --- ROS bags, written here with rosbags' own writers -------------------------------------------

def _imu_messages(store, t_ns, w, zero_stamps=False, frame_ids="imu", stamp=None):
    T = store.types
    out = []
    frames = [frame_ids] * len(t_ns) if isinstance(frame_ids, str) else frame_ids
    seq = ({"seq": 0} if "seq" in [f for f, _ in store.fielddefs["std_msgs/msg/Header"][1]]
           else {})                       # ROS 1's Header has a seq, ROS 2's none
    for tk, wk, frame in zip(t_ns, w, frames):
        sec, nsec = stamp or ((0, 0) if zero_stamps else divmod(int(tk), 1_000_000_000))
        msg = T["sensor_msgs/msg/Imu"](
            header=T["std_msgs/msg/Header"](**seq, stamp=T["builtin_interfaces/msg/Time"](
                sec=sec, nanosec=nsec), frame_id=frame),
            orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
            orientation_covariance=np.zeros(9),
            angular_velocity=T["geometry_msgs/msg/Vector3"](x=wk[0], y=wk[1], z=wk[2]),
            angular_velocity_covariance=np.zeros(9),
            linear_acceleration=T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=9.81),
            linear_acceleration_covariance=np.zeros(9))
        out.append((int(tk), msg))
    return out


def _write_bag(path, ros, t_ns, w, topic="/imu", zero_stamps=False, extra_topic=None,
               frame_ids="imu", store_name="ROS2_HUMBLE", little_endian=True, received=None,
               storage="SQLITE3", stamp=None):
    from rosbags.typesys import Stores, get_typestore
    store = get_typestore(getattr(Stores, store_name))
    msgtype = "sensor_msgs/msg/Imu"
    if ros == 1:
        from rosbags.rosbag1 import Writer
        writer, ser = Writer(path), store.serialize_ros1
    else:
        from rosbags.rosbag2 import StoragePlugin, Writer
        writer = Writer(path, version=9, storage_plugin=getattr(StoragePlugin, storage))

        def ser(msg, msgtype):
            return store.serialize_cdr(msg, msgtype, little_endian=little_endian)
    with writer:
        conn = writer.add_connection(topic, msgtype, typestore=store)
        other = (writer.add_connection(extra_topic, msgtype, typestore=store)
                 if extra_topic else None)
        rx = t_ns + 5000 if received is None else received     # received 5 us after the stamp
        for rk, (tk, msg) in zip(rx, _imu_messages(store, t_ns, w, zero_stamps, frame_ids,
                                                           stamp)):
            writer.write(conn, int(rk), ser(msg, msgtype))
            if other is not None:
                writer.write(other, int(rk) + 1000, ser(msg, msgtype))
    return str(path)


@pytest.mark.parametrize("ros, name", [(1, "imu.bag"), (2, "imu_ros2")])
def test_bag_imu_read_in_rad_s_with_header_stamps(tmp_path, ros, name):
    # 200 Hz: stamps every 5 ms from 2024 (epoch ns); the rates are rad/s by the message's
    # definition; a gap of 2 missing messages before row 30 (split), 3 messages per chunk
    n = 60
    t = 1_717_000_000_000_000_000 + 5_000_000 * np.arange(n)
    t[30:] += 10_000_000
    w = np.column_stack([0.01 * np.arange(n), -0.02 * np.ones(n), np.zeros(n)])
    path = _write_bag(tmp_path / name, ros, t, w)
    r = open_recording(path, split_at_gaps=True, chunk_samples=7, require_static=False)
    assert r.axes == ("angular_velocity.x", "angular_velocity.y", "angular_velocity.z")
    assert r.unit == "rad/s" and "sensor_msgs/Imu" in r.unit_from
    assert_allclose(r.fs_hz, 200.0, rtol=1e-12)
    assert [(s.kind, s.index, s.missing) for s in r.time_report.steps] == [("gap", 30, 2)]
    assert [(s.start, s.n_samples) for s in r.segments] == [(0, 30), (30, 30)]
    assert_allclose(np.concatenate([s.read() for s in r.segments]), w, rtol=1e-15)
    assert "header stamps" in r.time_report.source
    with pytest.raises(ValueError, match=r"'/imu header stamps', sample 30 .*gap of 0.015 s"):
        open_recording(path)
    with pytest.raises(ValueError, match="unit 'deg/s' given, but sensor_msgs/Imu defines"):
        open_recording(path, unit="deg/s")
    if ros == 2:                     # the bag's .db3 file names its directory
        (db3,) = (tmp_path / name).glob("*.db3")
        assert open_recording(str(db3), split_at_gaps=True).segments[1].n_samples == 30


def test_bag_zero_stamps_use_receive_time_and_topic_choice(tmp_path):
    n = 40
    t = 1_717_000_000_000_000_000 + 10_000_000 * np.arange(n)      # 100 Hz
    w = np.tile([0.001, 0.002, 0.003], (n, 1))
    path = _write_bag(tmp_path / "two.bag", 1, t, w, zero_stamps=True, extra_topic="/imu2")
    with pytest.raises(ValueError, match=r"2 topics of type sensor_msgs/Imu \(\['/imu', "
                                         r"'/imu2'\]\); name one with topic="):
        open_recording(path)
    r = open_recording(path, topic="/imu2", require_static=False)
    assert "receive times" in r.time_report.source
    assert_allclose(r.fs_hz, 100.0, rtol=1e-12)
    assert_allclose(r.read(), w, rtol=1e-15)
    with pytest.raises(ValueError, match="topic '/cam' is not a sensor_msgs/Imu topic"):
        open_recording(path, topic="/cam")


def test_ros2_stamps_of_zero_ns_not_zero_stamps(tmp_path):
    # sec -1, nanosec 1e9: 0 ns, but not a stamp of zeros (rosbags' sec and nanosec say so), so
    # the header stamps (0 ns) time the messages, not the receive times; zero stamps, the
    # receive times
    n = 20
    t = 1_717_000_000_000_000_000 + 10_000_000 * np.arange(n)
    w = np.tile([0.001, 0.002, 0.003], (n, 1))
    for stamp, timed in [((-1, 1_000_000_000), np.zeros(n)), ((0, 0), t + 5000)]:
        path = _write_bag(tmp_path / f"imu{stamp[0]}", 2, t, w, stamp=stamp)
        src = bag_source(path, None, None, 8)
        assert ("receive times" in src.time_source) == (stamp == (0, 0))
        assert_array_equal(np.concatenate([t for t, _ in src.factory()]), timed)


def test_not_a_bag_refused_naming_it(tmp_path):
    fake = tmp_path / "fake.bag"
    fake.write_text("not a bag")
    with pytest.raises(ValueError, match="fake.bag: cannot be read as a ROS bag"):
        open_recording(str(fake))
    (tmp_path / "empty").mkdir()
    with pytest.raises(ValueError, match="empty: cannot be read as a ROS bag"):
        open_recording(str(tmp_path / "empty"))


# --- the fast path: raw messages of one length read as one byte array ------------------------

def _deserialised(path):
    """Header stamps (ns), receive times and angular_velocity of every message of the bag,
    read one by one by rosbags' own deserialisation: the reference of the fast path."""
    from pathlib import Path
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore
    with AnyReader([Path(path)], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as r:
        rows = [(r.deserialize(raw, c.msgtype), stamp, raw)
                for c, stamp, raw in r.messages(connections=r.connections)]
        fielddefs, cdr = r.typestore.fielddefs, r.is2
    t = np.array([m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec
                  for m, _, _ in rows])
    received = np.array([stamp for _, stamp, _ in rows])
    w = np.array([(m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z)
                  for m, _, _ in rows])
    raws = [raw for _, _, raw in rows]
    by_raw = {bytes(raw): m for m, _, raw in rows}      # deserialize(raw) for imu_block's check
    return t, received, w, raws, fielddefs, cdr, by_raw


def _answered(monkeypatch, name):
    """Patch bags.<name> to record, call by call, whether it gave an answer (not None)."""
    calls, real = [], getattr(bags, name)

    def counted(*args):
        out = real(*args)
        calls.append(out is not None)
        return out
    monkeypatch.setattr(bags, name, counted)
    return calls


def _counting_fast_path(monkeypatch):
    """Record, chunk by chunk, whether the fast path (bags.imu_block) read it."""
    return _answered(monkeypatch, "imu_block")


def _bag_data(n, seed):
    """Stamps from 2024 at 100 Hz and rates of every sign and size (a NaN, a -0.0 among them:
    bit-exact reading keeps them)."""
    rng = np.random.default_rng(seed)
    t = 1_717_000_000_123_456_789 + 10_000_000 * np.arange(n)
    w = rng.standard_normal((n, 3)) * 10.0 ** rng.integers(-12, 3, (n, 3))
    w[n // 2, 1], w[n // 3, 2] = np.nan, -0.0
    return t, w


@pytest.mark.parametrize("ros, store_name", [(1, "ROS2_HUMBLE"), (1, "ROS1_NOETIC"),
                                             (2, "ROS2_HUMBLE")])
@pytest.mark.parametrize("frame_id", ["", "a", "abc", "imu_lnk"])
def test_fast_path_reads_what_deserialisation_reads(tmp_path, monkeypatch, ros, store_name,
                                                   frame_id):
    # frame_id of 0, 1, 3, 7 characters: every padding before the float64 fields in CDR (the
    # string's length counts its NUL); ROS 1 bags with and without the Header's seq
    t, w = _bag_data(50, seed=len(frame_id))
    path = _write_bag(tmp_path / ("imu.bag" if ros == 1 else "imu"), ros, t, w, frame_ids=frame_id,
                      store_name=store_name)
    t_ref, _, w_ref, raws, fielddefs, cdr, deser = _deserialised(path)
    assert_array_equal(t_ref, t)
    block = imu_block(raws, fielddefs, cdr, lambda raw: deser[bytes(raw)])
    assert block is not None                  # the fast path is taken, and reads the same
    assert_array_equal(block[0], t_ref)
    assert_array_equal(block[1].view(np.int64), w_ref.view(np.int64))     # bit for bit
    src = bag_source(path, None, None, 7)
    fast = _counting_fast_path(monkeypatch)       # the factory's chunks, not bag_source's look
    parts = list(src.factory())
    assert [x.shape for _, x in parts] == [(7, 3)] * 7 + [(1, 3)]
    assert fast == [True] * 8
    assert_array_equal(np.concatenate([t for t, _ in parts]), t_ref)
    assert_array_equal(np.concatenate([x for _, x in parts]).view(np.int64),
                       w_ref.view(np.int64))
    src = bag_source(path, ["angular_velocity.z", "angular_velocity.x"], None, 16)
    assert_array_equal(np.concatenate([x for _, x in src.factory()]).view(np.int64),
                       w_ref[:, [2, 0]].view(np.int64))


@pytest.mark.parametrize("ros", [1, 2])
def test_mixed_frame_ids_and_receive_times_read_one_by_one(tmp_path, monkeypatch, ros):
    # frame_id lengths change within a chunk: those chunks are read message by message,
    # the chunks of one length (the first two, 8 messages of "abc") by the fast path; the
    # stamps all zero, so the receive times (stamp + 5 us) time the messages
    n = 40
    t, w = _bag_data(n, seed=3)
    frames = ["abc"] * 8 + [["", "a", "abc", "imu_lnk"][k % 4] for k in range(n - 8)]
    path = _write_bag(tmp_path / ("mixed.bag" if ros == 1 else "mixed"), ros, t, w,
                      frame_ids=frames, zero_stamps=True)
    _, received, w_ref, raws, fielddefs, cdr, deser = _deserialised(path)
    assert_array_equal(received, t + 5000)
    deserialize = lambda raw: deser[bytes(raw)]                        # noqa: E731
    assert imu_block(raws[8:12], fielddefs, cdr, deserialize) is None  # mixed lengths
    assert imu_block(raws[:8], fielddefs, cdr, deserialize) is not None
    src = bag_source(path, None, None, 4)
    fast = _counting_fast_path(monkeypatch)
    parts = list(src.factory())
    assert fast == [True, True] + [False] * 8
    assert_array_equal(np.concatenate([t for t, _ in parts]), t + 5000)
    assert_array_equal(np.concatenate([x for _, x in parts]).view(np.int64),
                       w_ref.view(np.int64))


def test_big_endian_cdr_read_one_by_one(tmp_path):
    t, w = _bag_data(20, seed=4)
    path = _write_bag(tmp_path / "be", 2, t, w, little_endian=False)
    t_ref, _, w_ref, raws, fielddefs, cdr, deser = _deserialised(path)
    assert bytes(raws[0][:2]) == b"\x00\x00"                         # CDR, big-endian
    assert imu_block(raws, fielddefs, cdr, lambda raw: deser[bytes(raw)]) is None
    parts = list(bag_source(path, None, None, 8).factory())
    assert_array_equal(np.concatenate([t for t, _ in parts]), t_ref)
    assert_array_equal(np.concatenate([x for _, x in parts]).view(np.int64),
                       w_ref.view(np.int64))


# --- ROS 2 sqlite: the topic's rows read directly, against rosbags' reading --------------------

def _two_file_bag(tmp_path, t, w, received):
    """One ROS 2 bag of two .db3 files (rosbags writes one file a bag: the second bag's file
    is moved into the first and its metadata.yaml lists both, counts added), its halves in
    time order as a split recording is; another Imu topic interleaved in both."""
    from ruamel.yaml import YAML
    h = len(t) // 2
    a = _write_bag(tmp_path / "a", 2, t[:h], w[:h], extra_topic="/other", received=received[:h])
    b = _write_bag(tmp_path / "b", 2, t[h:], w[h:], extra_topic="/other", received=received[h:])
    (tmp_path / "b" / "b.db3").rename(tmp_path / "a" / "b.db3")
    yaml = YAML(typ="safe")
    meta = yaml.load((tmp_path / "a" / "metadata.yaml").read_text())
    info = meta["rosbag2_bagfile_information"]
    extra = yaml.load((tmp_path / "b" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    info["relative_file_paths"].append("b.db3")
    info["files"] += extra["files"]
    info["message_count"] += extra["message_count"]
    info["duration"]["nanoseconds"] = int(received[-1] + 1000 - received[0])
    for mine, theirs in zip(info["topics_with_message_count"], extra["topics_with_message_count"]):
        mine["message_count"] += theirs["message_count"]
    with open(tmp_path / "a" / "metadata.yaml", "w") as f:
        yaml.dump(meta, f)
    return a


def _direct_and_rosbags(monkeypatch, path, chunk, **kw):
    """The factory's (t, x) read through sqlite directly, and through rosbags' messages (the
    direct path switched off); whether the direct path was taken; of each .db3 file, whether its
    messages were gathered in one value (_sqlite_gathered); of each chunk read directly, whether
    the fast path read it."""
    taken, rows, gathered, gather = [], bags._sqlite_rows, [], bags._sqlite_gathered

    def counted(*args):
        taken.append(True)
        yield from rows(*args)

    def gathering(*args):
        out = gather(*args)
        gathered.append(out is not None)
        return out
    monkeypatch.setattr(bags, "_sqlite_rows", counted)
    monkeypatch.setattr(bags, "_sqlite_gathered", gathering)
    src = bag_source(path, None, kw.get("topic"), chunk)
    fast = _counting_fast_path(monkeypatch)
    direct = list(src.factory())
    fast = list(fast)
    monkeypatch.setattr(bags, "_sqlite_files", lambda *args: None)
    monkeypatch.setattr(bags, "_ros2_direct", lambda *args: None)
    ref = list(bag_source(path, None, kw.get("topic"), chunk).factory())
    return direct, ref, bool(taken), gathered, fast


def _opened_directly(monkeypatch):
    """Record, call by call, whether bags._ros2_direct opened the bag (rosbags not opened)."""
    return _answered(monkeypatch, "_ros2_direct")


def _equal_to_rosbags(direct, ref, n):
    """The direct reading bit for bit rosbags' (deserialised one by one); n messages."""
    assert_array_equal(np.concatenate([t for t, _ in direct]), np.concatenate([t for t, _ in ref]))
    assert_array_equal(np.concatenate([x for _, x in direct]).view(np.int64),
                       np.concatenate([x for _, x in ref]).view(np.int64))
    assert sum(len(x) for _, x in direct) == n


def _tied_and_backward(t):
    """Receive times 5 us after the stamps, repeating in threes from message 20 (ties:
    rosbags' order by timestamp keeps the rows' order) and running backwards once at message
    50 (order by receive time, not by row)."""
    received = t + 5000
    received[20:29] = received[20:29:3].repeat(3)
    received[50], received[51] = received[51], received[50]
    return received


@pytest.mark.parametrize("case", ["interleaved", "two files", "db3 file", "zero stamps"])
def test_ros2_sqlite_rows_read_what_rosbags_reads(tmp_path, monkeypatch, case):
    # 70 messages, chunks of 8 (each file's rows chunked on their own, 35 + 35 in the two-file
    # bag); every file's messages gathered in one value, every chunk on the fast path
    n = 70
    t, w = _bag_data(n, seed=5)
    received = _tied_and_backward(t)
    if case == "two files":
        path = _two_file_bag(tmp_path, t, w, received)
    else:
        path = _write_bag(tmp_path / "imu", 2, t, w, extra_topic="/other", received=received,
                          zero_stamps=case == "zero stamps")
        if case == "db3 file":
            (tmp_path / "imu" / "metadata.yaml").unlink()         # a bare .db3 file
            path = str(tmp_path / "imu" / "imu.db3")
    opened = _opened_directly(monkeypatch)
    direct, ref, taken, gathered, fast = _direct_and_rosbags(monkeypatch, path, 8, topic="/imu")
    assert taken
    # one file beside its metadata.yaml opened directly; two files, a bare .db3 by rosbags
    assert any(opened) == (case in ("interleaved", "zero stamps"))
    assert gathered == [True] * (2 if case == "two files" else 1)
    assert fast == [True] * (10 if case == "two files" else 9)        # 5 + 5 chunks; 9
    t_ref = np.concatenate([t for t, _ in ref])
    order = np.argsort(received, kind="stable")       # rosbags' order, worked here
    assert_array_equal(t_ref, (received if case == "zero stamps" else t)[order])
    assert_array_equal(np.concatenate([x for _, x in ref]).view(np.int64),
                       w[order].view(np.int64))
    _equal_to_rosbags(direct, ref, n)


@pytest.mark.parametrize("case", ["lengths vary", "frame_ids vary", "too big"])
def test_ros2_sqlite_irregular_files_read_row_by_row(tmp_path, monkeypatch, case):
    # frame_ids "" / "imu_lnk" (messages of 316 and 324 bytes: no gathering, the rows read);
    # "" / "a" / "abc" (1, 2, 4 bytes with the NUL, each padded to the same 316-byte message:
    # gathered, but the chunks whose frame_id lengths differ read one by one, the first two
    # chunks, all "a", by the fast path); more bytes than _GATHER_BYTES. Another Imu topic
    # interleaved. The same values as rosbags'.
    n = 70
    t, w = _bag_data(n, seed=8)
    frames = {"lengths vary": ["", "imu_lnk"] * 35,
              "frame_ids vary": ["a"] * 16 + ["", "a", "abc"] * 18}.get(case, "imu")
    path = _write_bag(tmp_path / "imu", 2, t, w, frame_ids=frames, extra_topic="/other",
                      received=_tied_and_backward(t))
    if case == "too big":
        monkeypatch.setattr(bags, "_GATHER_BYTES", 70 * 40)       # 40 bytes a message read
    direct, ref, taken, gathered, fast = _direct_and_rosbags(monkeypatch, path, 8, topic="/imu")
    assert taken
    assert gathered == [case == "frame_ids vary"]
    assert fast == {"lengths vary": [False] * 9, "frame_ids vary": [True] * 2 + [False] * 7,
                    "too big": [True] * 9}[case]
    _equal_to_rosbags(direct, ref, n)


def test_ros2_mcap_read_by_rosbags(tmp_path, monkeypatch):
    # an MCAP bag has no sqlite rows: rosbags reads its messages, the same values
    t, w = _bag_data(20, seed=6)
    path = _write_bag(tmp_path / "imu", 2, t, w, storage="MCAP")
    direct, ref, taken, gathered, _ = _direct_and_rosbags(monkeypatch, path, 8)
    assert not taken and not gathered
    assert_array_equal(np.concatenate([t for t, _ in direct]), t)
    assert_array_equal(np.concatenate([x for _, x in direct]).view(np.int64), w.view(np.int64))


def _edit_bag(path, yaml_edit=None, sql=None):
    """Edit a ROS 2 bag written here: its metadata.yaml's topic /imu (yaml_edit(topic entry)), its
    .db3 file (the SQL statement)."""
    import sqlite3
    from pathlib import Path
    from ruamel.yaml import YAML
    if yaml_edit is not None:
        yaml = YAML(typ="safe")
        meta = yaml.load((Path(path) / "metadata.yaml").read_text())
        for entry in meta["rosbag2_bagfile_information"]["topics_with_message_count"]:
            if entry["topic_metadata"]["name"] == "/imu":
                yaml_edit(entry)
        with open(Path(path) / "metadata.yaml", "w") as f:
            yaml.dump(meta, f)
    if sql is not None:
        (db3,) = Path(path).glob("*.db3")
        with sqlite3.connect(db3) as con:
            con.execute(sql)
        con.close()


@pytest.mark.parametrize("frames", ["imu", "mixed"])
def test_ros2_count_not_metadata_yaml_hands_the_bag_to_rosbags(tmp_path, monkeypatch, frames):
    # metadata.yaml counts 69 messages of /imu, the .db3 holds 70: the bag opened directly, the
    # file counted before anything is yielded (by the gathering; frame_ids of two lengths: by a
    # count of the rows read one by one), the count refused, rosbags reads the bag: the 70
    # messages, rosbags' values
    n = 70
    t, w = _bag_data(n, seed=11)
    path = _write_bag(tmp_path / "imu", 2, t, w, extra_topic="/other",
                      frame_ids=["", "imu_lnk"] * 35 if frames == "mixed" else frames,
                      received=_tied_and_backward(t))
    _edit_bag(path, yaml_edit=lambda e: e.update(message_count=n - 1))
    from rosbags.highlevel import AnyReader
    src, rosbags_opened, really = bag_source(path, None, "/imu", 8), [], AnyReader.open
    monkeypatch.setattr(AnyReader, "open", lambda self: rosbags_opened.append(1) or really(self))
    assert sum(len(t) for t, _ in src.factory()) == n and rosbags_opened == [1]
    monkeypatch.setattr(AnyReader, "open", really)
    opened = _opened_directly(monkeypatch)
    direct, ref, taken, gathered, fast = _direct_and_rosbags(monkeypatch, path, 8, topic="/imu")
    assert opened[0] and taken
    assert gathered == [False]                         # the count is not metadata.yaml's
    assert len(fast) == 9                              # 8 + ... + 6: rosbags' messages, once
    _equal_to_rosbags(direct, ref, n)
    order = np.argsort(_tied_and_backward(t), kind="stable")
    assert_array_equal(np.concatenate([x for _, x in ref]).view(np.int64),
                       w[order].view(np.int64))


def test_ros2_miscount_after_messages_read_raises(tmp_path, monkeypatch):
    # a count found wrong once messages were yielded (no fallback then): ValueError naming the
    # bag, never the rest read twice
    t, w = _bag_data(20, seed=12)
    path = _write_bag(tmp_path / "imu", 2, t, w)
    rows = bags._sqlite_rows

    def miscounting(*args):
        yield next(rows(*args))
        raise bags._Miscounted("metadata.yaml counts 19 messages of the topic, imu.db3 holds 20")
    monkeypatch.setattr(bags, "_sqlite_rows", miscounting)
    parts = bag_source(path, None, None, 8).factory()
    assert len(next(parts)[0]) == 8
    with pytest.raises(ValueError, match=r"imu: metadata.yaml counts 19 messages of the topic, "
                                         r"imu.db3 holds 20"):
        next(parts)


def test_ros2_imu_of_another_definition_read_by_rosbags(tmp_path, monkeypatch):
    # the bag's own sensor_msgs/msg/Imu (header, angular_velocity, a temperature: not Humble's,
    # its RIHS01 hash another): rosbags opens the bag and reads it by that definition, the
    # stamps and rates as written
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore, get_types_from_msg
    humble = get_typestore(Stores.ROS2_HUMBLE)
    store = get_typestore(Stores.EMPTY)
    store.register({k: humble.fielddefs[k] for k in ("std_msgs/msg/Header",
                    "builtin_interfaces/msg/Time", "geometry_msgs/msg/Vector3")})
    store.register(get_types_from_msg("std_msgs/Header header\ngeometry_msgs/Vector3 "
                                      "angular_velocity\nfloat64 temperature",
                                      "sensor_msgs/msg/Imu"))
    assert store.hash_rihs01("sensor_msgs/msg/Imu") != humble.hash_rihs01("sensor_msgs/msg/Imu")
    t, w = _bag_data(20, seed=13)
    T = store.types
    with Writer(tmp_path / "imu", version=9, storage_plugin=StoragePlugin.SQLITE3) as writer:
        conn = writer.add_connection("/imu", "sensor_msgs/msg/Imu", typestore=store)
        for tk, wk in zip(t.tolist(), w.tolist()):
            sec, nsec = divmod(tk, 1_000_000_000)
            msg = T["sensor_msgs/msg/Imu"](
                header=T["std_msgs/msg/Header"](stamp=T["builtin_interfaces/msg/Time"](
                    sec=sec, nanosec=nsec), frame_id="imu"),
                angular_velocity=T["geometry_msgs/msg/Vector3"](x=wk[0], y=wk[1], z=wk[2]),
                temperature=25.0)
            writer.write(conn, tk + 5000, store.serialize_cdr(msg, "sensor_msgs/msg/Imu"))
    opened = _opened_directly(monkeypatch)
    parts = list(bag_source(str(tmp_path / "imu"), None, None, 8).factory())
    assert opened == [False]
    assert_array_equal(np.concatenate([t for t, _ in parts]), t)
    assert_array_equal(np.concatenate([x for _, x in parts]).view(np.int64), w.view(np.int64))


@pytest.mark.parametrize("edit", ["qos", "digest"])
def test_ros2_topic_row_rosbags_does_not_match_left_to_it(tmp_path, monkeypatch, edit):
    # the .db3's topic row of /imu with QoS profiles, or a type hash, that metadata.yaml's /imu
    # does not have: rosbags matches no row to the topic, reads none of its messages and says
    # so; the direct opening leaves the bag to it (it would read the row's messages)
    t, w = _bag_data(20, seed=14)
    path = _write_bag(tmp_path / "imu", 2, t, w)
    qos = ("- history: 1\n  depth: 5\n  reliability: 1\n  durability: 2\n  deadline: {sec: 0, "
           "nsec: 0}\n  lifespan: {sec: 0, nsec: 0}\n  liveliness: 1\n  liveliness_lease_duration:"
           " {sec: 0, nsec: 0}\n  avoid_ros_namespace_conventions: false\n")
    column, value = {"qos": ("offered_qos_profiles", qos),
                     "digest": ("type_description_hash", "RIHS01_" + "0" * 64)}[edit]
    _edit_bag(path, sql=f"UPDATE topics SET {column} = '{value}' WHERE name = '/imu'")
    opened = _opened_directly(monkeypatch)
    with pytest.raises(ValueError, match="imu: topic '/imu' holds no message"):
        bag_source(path, None, None, 8)
    assert opened == [False]


@pytest.mark.parametrize("ros, storage, opened", [(1, None, 0), (2, "SQLITE3", 0),
                                                  (2, "MCAP", 2)])
def test_bag_opened_once_per_pass_and_closed(tmp_path, monkeypatch, ros, storage, opened):
    # open_recording and a read: rosbags never opens a ROS 1 bag (its index and chunks read
    # directly) nor a plain ROS 2 sqlite bag (its metadata.yaml, topics table and rows read
    # directly); an MCAP bag once per pass (bag_source's reader taken by the checking pass's
    # factory call, the read's own); every reader closed, also one no factory call took
    import gc
    from rosbags.highlevel import AnyReader
    t = 1_717_000_000_000_000_000 + 10_000_000 * np.arange(30)
    w = np.random.default_rng(7).normal(0.0, 1e-3, (30, 3))
    path = _write_bag(tmp_path / ("imu.bag" if ros == 1 else "imu"), ros, t, w,
                      storage=storage or "SQLITE3")
    counts = {"open": 0, "close": 0}
    for name in counts:
        def counted(self, _f=getattr(AnyReader, name), _name=name):
            counts[_name] += 1
            return _f(self)
        monkeypatch.setattr(AnyReader, name, counted)
    r = open_recording(path, chunk_samples=8, require_static=False)
    assert_array_equal(r.read().view(np.int64), w.view(np.int64))
    assert counts == {"open": opened, "close": opened}
    src = bag_source(path, None, None, 8)                  # never read
    again = opened + (storage == "MCAP")
    assert counts["open"] == again
    del src
    gc.collect()
    assert counts == {"open": again, "close": again}


# --- ROS 1 .bag: the index and the chunks read directly, against rosbags' reading -------------

def _write_ros1(path, writes, compression=None, chunk_bytes=2000):
    """A ROS 1 bag of the writes [(topic, callerid, receive time ns, stamp ns, (wx, wy, wz),
    frame_id)] in write order, one connection per (topic, callerid), chunks of about
    ``chunk_bytes`` (5 Imu messages), uncompressed or bz2 / lz4."""
    from rosbags.rosbag1 import Writer
    from rosbags.typesys import Stores, get_typestore
    store = get_typestore(Stores.ROS2_HUMBLE)
    writer = Writer(path)
    writer.chunk_threshold = chunk_bytes
    if compression:
        writer.set_compression(getattr(Writer.CompressionFormat, compression.upper()))
    conns = {}
    with writer:
        for topic, caller, rx, stamp, wk, frame in writes:
            if (topic, caller) not in conns:
                conns[topic, caller] = writer.add_connection(topic, "sensor_msgs/msg/Imu",
                                                             typestore=store, callerid=caller)
            (_, msg), = _imu_messages(store, [stamp], [wk], stamp == 0, frame)
            writer.write(conns[topic, caller], int(rx), store.serialize_ros1(
                msg, "sensor_msgs/msg/Imu"))
    return str(path)


def _rosbags_topic(path, topic):
    """Header stamps, receive times and angular_velocity of the topic's messages as rosbags
    reads and deserialises them, in its order."""
    from pathlib import Path
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore
    with AnyReader([Path(path)], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as r:
        rows = [(r.deserialize(raw, c.msgtype), rx) for c, rx, raw in
                r.messages(connections=[c for c in r.connections if c.topic == topic])]
    return (np.array([m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec
                      for m, _ in rows]), np.array([rx for _, rx in rows]),
            np.array([(m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z)
                      for m, _ in rows]))


def _ros1_read(monkeypatch, path, chunk, topic="/imu"):
    """The factory's (t, x) concatenated, and whether the bag was read directly throughout
    (rosbags never opened)."""
    from rosbags.highlevel import AnyReader
    taken, direct, opened = [], bags._ros1_direct, AnyReader.open

    def counted(*args):
        out = direct(*args)
        taken.append(out is not None)
        return out

    def opening(self):
        taken.append("rosbags")
        return opened(self)
    monkeypatch.setattr(bags, "_ros1_direct", counted)
    monkeypatch.setattr(AnyReader, "open", opening)
    parts = list(bag_source(path, None, topic, chunk).factory())
    monkeypatch.setattr(bags, "_ros1_direct", direct)
    monkeypatch.setattr(AnyReader, "open", opened)
    return (np.concatenate([t for t, _ in parts]), np.concatenate([x for _, x in parts]),
            taken == [True])


def _ros1_writes(n, seed, case):
    """n Imu messages on /imu (stamps at 100 Hz, received 5 us later) and, for each, one on
    /other; the case's twist on them."""
    t, w = _bag_data(n, seed)
    rx = t + 5000
    callers = ["a"] * n
    frames = ["imu"] * n
    if case == "two connections":             # alternating, the receive times tied in pairs
        callers = ["ab"[k % 2] for k in range(n)]
        rx[1::2] = rx[0::2]
    if case == "out of order":                 # the second 20 received before the first 20
        rx[:20], rx[20:40] = rx[20:40].copy(), rx[:20].copy()
        rx[45:48] = rx[45]                     # and ties within one connection, across chunks
    if case == "frame ids vary":
        frames = [["", "a", "abc", "imu_lnk"][k % 4] for k in range(n // 2)] + ["imu"] * (
            n - n // 2)                        # lengths vary in the first half
    stamps = np.zeros(n, np.int64) if case == "zero stamps" else t
    writes = []
    for k in range(n):
        writes.append(("/imu", callers[k], rx[k], stamps[k], w[k], frames[k]))
        writes.append(("/other", "a", rx[k] + 1000, stamps[k], -w[k], "other"))
    return writes, t, w, rx


@pytest.mark.parametrize("case, compression", [
    ("interleaved", None), ("interleaved", "bz2"), ("interleaved", "lz4"),
    ("two connections", None), ("out of order", "bz2"), ("frame ids vary", None),
    ("zero stamps", None)])
def test_ros1_read_directly_reads_what_rosbags_reads(tmp_path, monkeypatch, case, compression):
    # 60 Imu messages on /imu and 60 on /other, interleaved, in chunks of 2000 bytes (about 3 of
    # each a chunk: some 20 chunks), read 7 at a time (a read across chunks)
    writes, t, w, rx = _ros1_writes(60, seed=8, case=case)
    path = _write_ros1(tmp_path / "imu.bag", writes, compression)
    t_ref, rx_ref, w_ref = _rosbags_topic(path, "/imu")
    order = np.argsort(rx, kind="stable")      # rosbags' order, worked here: by receive time,
    if case == "two connections":              # ties by connection ("a" first), then as written
        order = np.lexsort((np.arange(60), np.arange(60) % 2, rx))
    assert_array_equal(rx_ref, rx[order])
    assert_array_equal(w_ref.view(np.int64), w[order].view(np.int64))
    t_got, x_got, direct = _ros1_read(monkeypatch, path, 7)
    assert direct
    assert_array_equal(t_got, rx_ref if case == "zero stamps" else t_ref)
    assert_array_equal(x_got.view(np.int64), w_ref.view(np.int64))      # bit for bit
    other = _ros1_read(monkeypatch, path, 7, topic="/other")
    assert_allclose(other[1], -w_ref, rtol=0, atol=0)


def test_ros1_chunks_of_one_length_take_the_fast_path(tmp_path, monkeypatch):
    # frame_id lengths vary in the first 15 messages (chunks of about 3): the reads of 6 that hold
    # any of them (the first 3) are read one by one (the same values); the last 2, of one
    # length, by imu_block on the rows gathered across two chunks each
    writes, t, w, rx = _ros1_writes(30, seed=9, case="frame ids vary")
    path = _write_ros1(tmp_path / "imu.bag", [x for x in writes if x[0] == "/imu"],
                       chunk_bytes=1000)
    src = bag_source(path, None, None, 6)
    fast = _counting_fast_path(monkeypatch)
    parts = list(src.factory())
    assert fast == [False, False, False, True, True]
    assert_array_equal(np.concatenate([t for t, _ in parts]), t)
    assert_array_equal(np.concatenate([x for _, x in parts]).view(np.int64), w.view(np.int64))


def test_ros1_irregular_chunk_leaves_the_rest_to_rosbags(tmp_path, monkeypatch):
    # a chunk the direct reader refuses (here: its third) has it and the rest read by rosbags,
    # from the message reached: every message once, in order, the same values
    writes, t, w, rx = _ros1_writes(40, seed=10, case="interleaved")
    path = _write_ros1(tmp_path / "imu.bag", writes)
    calls, gather = [], rosbag1_direct._messages

    def refusing(*args):
        calls.append(True)
        if len(calls) == 3:
            raise bag_layout.Irregular("planted")
        return gather(*args)
    src = bag_source(path, None, "/imu", 4)
    monkeypatch.setattr(rosbag1_direct, "_messages", refusing)
    parts = list(src.factory())
    assert len(calls) == 3
    assert [len(x) for _, x in parts] == [4] * 10
    assert_array_equal(np.concatenate([t for t, _ in parts]), t)
    assert_array_equal(np.concatenate([x for _, x in parts]).view(np.int64), w.view(np.int64))


@pytest.mark.parametrize("ahead", [0, 1, 3])
def test_ros1_chunks_decompressed_ahead_bounded_and_in_order(tmp_path, monkeypatch, ahead):
    # bz2 chunks, the topic's messages out of time order across chunks (chunks reached more than
    # once): decompressed ahead in threads, read in rosbags' order all the same (its values); at
    # the k-th chunk reached (k = 1, 2, ...) no more than k + ahead decompressed; ahead < 0 refused
    import bz2
    writes, t, w, rx = _ros1_writes(60, seed=15, case="out of order")
    path = _write_ros1(tmp_path / "imu.bag", writes, "bz2")
    t_ref, rx_ref, w_ref = _rosbags_topic(path, "/imu")
    index = rosbag1_direct.read_index(path)
    plan = rosbag1_direct.message_order(index, [c for c, topic, _ in index["connections"]
                                                if topic == "/imu"])
    started, reached, gather, decompress = [], [], rosbag1_direct._messages, bz2.decompress

    def decompressing(data):
        started.append(True)
        return decompress(data)

    def gathering(*args):
        reached.append(len(started))
        return gather(*args)
    monkeypatch.setattr(bz2, "decompress", decompressing)
    monkeypatch.setattr(rosbag1_direct, "_messages", gathering)
    parts = list(rosbag1_direct.batches(path, index, plan, 7, ahead))
    ks = plan["chunk"]
    assert len(reached) == 1 + np.count_nonzero(np.diff(ks)) > len(set(ks.tolist()))  # revisits
    assert all(s <= k + ahead for k, s in enumerate(reached, 1))
    assert len(started) == len(reached)
    assert_array_equal(np.concatenate([r for r, _ in parts]), rx_ref)
    raws = [raw.tobytes() for _, b in parts for raw in b]
    from rosbags.typesys import Stores, get_typestore
    store = get_typestore(Stores.ROS2_HUMBLE)
    got = np.array([[getattr(store.deserialize_ros1(raw, "sensor_msgs/msg/Imu").angular_velocity,
                             a) for a in "xyz"] for raw in raws])
    assert_array_equal(got.view(np.int64), w_ref.view(np.int64))
    with pytest.raises(ValueError, match="ahead must be 0 or more, got -1"):
        next(rosbag1_direct.batches(path, index, plan, 7, -1))
