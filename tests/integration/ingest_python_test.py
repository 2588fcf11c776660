"""Feeding legd scans from another process (Perception.PublishScans), as a
robot's own ROS node or script would: a real leg_tracker benchmark bag is
read with Debian's python3-rosbag and replayed at its recorded rate into
legd started with --lidar=ingest://, with each scan's odometry pose
computed the way legd's bag reader does (odometry interpolated at the scan
stamp, composed with the static base->laser transform). The tracks legd
streams back must be legd-eval's on the same bag, scan for scan; the time
from sending a scan to receiving its tracks is printed (it is measured
here, not asserted: speed belongs in benchmarks).
"""

import bisect
import math
import os
import re
import shutil
import subprocess
import tempfile
import threading
import time
import unittest

import legd_daemon
import legd_stubs

SOURCE = os.environ["LEGD_SOURCE_DIR"]
BIN = os.environ["LEGD_BIN_DIR"]
DATA = os.environ["LEGD_DATA_DIR"]
BAG = os.path.join(DATA, "leg_tracker_benchmarks", "general_tracking_moving_1.bag")
# The first 300 scans: 20 s of the bag at its recorded rate.
SCANS = int(os.environ.get("LEGD_INGEST_SCANS", "300"))

WORK = tempfile.mkdtemp(prefix="legd_ingest_")
legd_stubs.generate(WORK)
import grpc  # noqa: E402
import rosbag  # noqa: E402
from legd.v1 import perception_service_pb2 as ppb, perception_service_pb2_grpc as pgrpc  # noqa: E402
from legd.v1 import streams_pb2  # noqa: E402


def yaw_of(q):
    """Heading of a quaternion about z, as legd's bag reader takes it."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def stamp_ns(t):
    return t.secs * 1_000_000_000 + t.nsecs


class Recording:
    """The bag's scans with their odometry poses, and its record times."""

    def __init__(self, path, count):
        bag = rosbag.Bag(path)
        self.scans, odom, tfs = [], [], []
        for topic, msg, t in bag.read_messages(topics=["/scan", "/odom", "/tf"]):
            if topic == "/scan":
                self.scans.append((stamp_ns(t), msg))
            elif topic == "/odom":
                p = msg.pose.pose
                odom.append((stamp_ns(msg.header.stamp), (p.position.x, p.position.y, yaw_of(p.orientation))))
            else:
                for ts in msg.transforms:
                    tfs.append((ts.child_frame_id.lstrip("/"), ts.transform))
        bag.close()
        self.scans = self.scans[:count]
        odom.sort(key=lambda o: o[0])
        self.odom_t = [o[0] for o in odom]
        self.odom = [o[1] for o in odom]
        laser = self.scans[0][1].header.frame_id.lstrip("/")
        self.base_to_laser = (0.0, 0.0, 0.0)
        for child, tr in tfs:
            if child == laser:
                self.base_to_laser = (tr.translation.x, tr.translation.y, yaw_of(tr.rotation))

    def pose_at(self, t_ns):
        i = bisect.bisect_left(self.odom_t, t_ns)
        if i == 0:
            base = self.odom[0]
        elif i == len(self.odom):
            base = self.odom[-1]
        else:
            (ta, a), (tb, b) = (self.odom_t[i - 1], self.odom[i - 1]), (self.odom_t[i], self.odom[i])
            span = (tb - ta) / 1e9
            u = ((t_ns - ta) / 1e9) / span if span > 0 else 0.0
            base = (a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]), a[2] + u * wrap(b[2] - a[2]))
        m = self.base_to_laser
        c, s = math.cos(base[2]), math.sin(base[2])
        return (base[0] + c * m[0] - s * m[1], base[1] + s * m[0] + c * m[1], wrap(base[2] + m[2]))

    def request(self, k):
        _, msg = self.scans[k]
        r = ppb.PublishScansRequest()
        s = r.scan
        s.acquisition_time.seconds = msg.header.stamp.secs
        s.acquisition_time.nanos = msg.header.stamp.nsecs
        s.scan_number = msg.header.seq
        s.angle_min_rad = msg.angle_min
        s.angle_increment_rad = msg.angle_increment
        s.range_min_m = msg.range_min
        s.range_max_m = msg.range_max
        s.ranges_m.extend(msg.ranges)
        s.intensities.extend(msg.intensities)
        s.scan_duration_s = msg.time_increment * (len(msg.ranges) - 1)
        x, y, yaw = self.pose_at(stamp_ns(msg.header.stamp))
        r.odometry_pose.x_m, r.odometry_pose.y_m, r.odometry_pose.yaw_rad = x, y, yaw
        return r


def legd_eval_people(count):
    """legd-eval's tracked people per scan: {scan: [(id, x, y)]} in the laser frame."""
    out = subprocess.run([os.path.join(BIN, "legd-eval"), "--dataset=bag://" + BAG, "--trace",
                          "--frames=%d" % count], capture_output=True, text=True, timeout=300, check=True)
    people = {}
    for line in out.stderr.splitlines():
        m = re.match(r"frame (\d+) gt.*\| people(.*)\| clusters", line)
        if m:
            people[int(m.group(1))] = [(int(i), float(x), float(y))
                                       for i, x, y in re.findall(r"(\d+)@\(([^,]+),([^)]+)\)", m.group(2))]
    return people


class IngestFromPython(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.legd = legd_daemon.Legd(WORK, BIN, ["--web_address=none", "--lidar=ingest://bag_replay"])
        cls.channel = grpc.insecure_channel(cls.legd.address)
        cls.perception = pgrpc.PerceptionStub(cls.channel)

    @classmethod
    def tearDownClass(cls):
        cls.channel.close()
        cls.legd.stop()
        shutil.rmtree(WORK, ignore_errors=True)

    def test_1_a_replayed_bag_tracks_as_legd_eval_does(self):
        rec = Recording(BAG, SCANS)
        expected = legd_eval_people(len(rec.scans))
        self.assertGreater(sum(len(p) for p in expected.values()), 100, "the bag has people to track")

        # Tracks by acquisition time (ns), with when they came.
        tracks, arrived = {}, {}
        stream = self.perception.StreamTracks(ppb.StreamTracksRequest(frame=streams_pb2.FRAME_SENSOR))
        subscribed = threading.Event()

        def listen():
            try:
                for frame in stream:
                    subscribed.set()
                    t = frame.acquisition_time.seconds * 1_000_000_000 + frame.acquisition_time.nanos
                    tracks[t] = [(tr.id, tr.x_m, tr.y_m) for tr in frame.tracks]
                    arrived[t] = time.monotonic()
            except grpc.RpcError as e:
                if e.code() != grpc.StatusCode.CANCELLED:
                    raise

        listener = threading.Thread(target=listen)
        listener.start()
        # The stream is open once the channel is; frames flow only once fed.
        grpc.channel_ready_future(self.channel).result(timeout=10)
        time.sleep(0.5)

        sent = {}

        def replay():
            start = time.monotonic()
            t0 = rec.scans[0][0]
            for k, (t_rec, msg) in enumerate(rec.scans):
                delay = start + (t_rec - t0) / 1e9 - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
                r = rec.request(k)
                sent[stamp_ns(msg.header.stamp)] = time.monotonic()
                yield r

        reply = self.perception.PublishScans(replay(), timeout=120)
        self.assertEqual(reply.scans_accepted, len(rec.scans))
        last = stamp_ns(rec.scans[-1][1].header.stamp)
        deadline = time.monotonic() + 10
        while last not in tracks and time.monotonic() < deadline:
            time.sleep(0.05)
        stream.cancel()
        listener.join(timeout=10)
        self.assertTrue(subscribed.is_set(), "StreamTracks delivered frames")

        compared = 0
        for k, (_, msg) in enumerate(rec.scans):
            t = stamp_ns(msg.header.stamp)
            self.assertIn(t, tracks, "tracks of scan %d arrived" % k)
            got = sorted(tracks[t])
            want = sorted(expected.get(k, []))
            self.assertEqual([g[0] for g in got], [w[0] for w in want], "track ids of scan %d" % k)
            for g, w in zip(got, want):
                # legd-eval's trace prints 6 significant digits.
                self.assertAlmostEqual(g[1], w[1], delta=1e-4 * max(1.0, abs(w[1])), msg="x of %d in scan %d" % (g[0], k))
                self.assertAlmostEqual(g[2], w[2], delta=1e-4 * max(1.0, abs(w[2])), msg="y of %d in scan %d" % (g[0], k))
                compared += 1
        latencies = sorted(1000 * (arrived[t] - sent[t]) for t in sent if t in arrived)
        print("\ningest: %d scans replayed at the bag's rate, %d tracks equal legd-eval's; PublishScans -> "
              "StreamTracks latency median %.2f ms, p90 %.2f ms, max %.2f ms (Python client, loopback)"
              % (len(rec.scans), compared, latencies[len(latencies) // 2],
                 latencies[int(0.9 * (len(latencies) - 1))], latencies[-1]), flush=True)

    def test_2_one_feeder_at_a_time_and_bad_scans_are_named(self):
        # The bag's scans after those test 1 fed: acquisition times only go on.
        rec = Recording(BAG, SCANS + 3)
        release = threading.Event()

        def slow():
            yield rec.request(SCANS)
            release.wait(10)

        first = self.perception.PublishScans.future(slow(), timeout=20)
        time.sleep(0.5)  # the first call holds the feed
        with self.assertRaises(grpc.RpcError) as second:
            self.perception.PublishScans(iter([rec.request(SCANS + 1)]), timeout=10)
        self.assertEqual(second.exception.code(), grpc.StatusCode.FAILED_PRECONDITION)
        self.assertIn("one client at a time", second.exception.details())
        self.assertEqual(legd_stubs.rich_status(second.exception)[1].reason, "FEEDER_BUSY")
        release.set()
        self.assertEqual(first.result(timeout=10).scans_accepted, 1)

        # The feed is free again; a bad scan ends the call naming its field.
        bad = rec.request(SCANS + 2)
        bad.scan.angle_increment_rad = 0
        with self.assertRaises(grpc.RpcError) as refused:
            self.perception.PublishScans(iter([bad]), timeout=10)
        self.assertEqual(refused.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("scan.angle_increment_rad", refused.exception.details())


if __name__ == "__main__":
    unittest.main()
