"""The streaming API from Python, as a robot developer's script would use it.

Stubs are generated at test time from the project's .proto files with
protoc and grpc_python_plugin (Debian's python3-grpcio runs them); the
real legd binary runs the built-in simulation on free loopback ports.
"""

import math
import os
import shutil
import sys
import tempfile
import time
import unittest

import legd_daemon
import legd_stubs

SOURCE = os.environ["LEGD_SOURCE_DIR"]
BIN = os.environ["LEGD_BIN_DIR"]

WORK = tempfile.mkdtemp(prefix="legd_py_")


legd_stubs.generate(WORK)
import grpc  # noqa: E402
from health_check import health_pb2, health_pb2_grpc  # noqa: E402
from legd.v1 import daemon_pb2, daemon_pb2_grpc  # noqa: E402
from legd.v1 import following_service_pb2 as fpb, following_service_pb2_grpc as fgrpc  # noqa: E402
from legd.v1 import perception_service_pb2 as ppb, perception_service_pb2_grpc as pgrpc  # noqa: E402
from legd.v1 import streams_pb2  # noqa: E402

rich_status = legd_stubs.rich_status


def first(stream, n, timeout=15.0):
    """The first n frames of a server stream, then cancel it."""
    frames = []
    deadline = time.monotonic() + timeout
    for frame in stream:
        frames.append(frame)
        if len(frames) >= n or time.monotonic() > deadline:
            break
    stream.cancel()
    return frames


class LegdFromPython(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.legd = legd_daemon.Legd(WORK, BIN, ["--web_address=127.0.0.1:0"])
        cls.channel = grpc.insecure_channel(cls.legd.address)
        cls.perception = pgrpc.PerceptionStub(cls.channel)
        cls.following = fgrpc.FollowingStub(cls.channel)
        cls.daemon = daemon_pb2_grpc.DaemonStub(cls.channel)
        cls.health = health_pb2_grpc.HealthStub(cls.channel)

    @classmethod
    def tearDownClass(cls):
        cls.channel.close()
        cls.legd.stop()
        shutil.rmtree(WORK, ignore_errors=True)

    def confirmed_track(self):
        stream = self.perception.StreamTracks(ppb.StreamTracksRequest(), timeout=15)
        try:
            for frame in stream:
                for t in frame.tracks:
                    if t.state == ppb.TRACK_STATE_CONFIRMED:
                        return t.id
        finally:
            stream.cancel()
        self.fail("no confirmed person in the simulation")

    def test_health_and_status(self):
        self.assertEqual(self.health.Check(health_pb2.HealthCheckRequest(service="legd.v1.Daemon"), timeout=5).status,
                         health_pb2.HealthCheckResponse.SERVING)
        # Perception serves once the simulated LiDAR streams (bounded wait).
        deadline = time.monotonic() + 20
        while True:
            r = self.health.Check(health_pb2.HealthCheckRequest(service="legd.v1.Perception"), timeout=5)
            if r.status == health_pb2.HealthCheckResponse.SERVING or time.monotonic() > deadline:
                break
            time.sleep(0.05)
        self.assertEqual(r.status, health_pb2.HealthCheckResponse.SERVING)
        st = self.daemon.GetStatus(daemon_pb2.GetStatusRequest(), timeout=5)
        self.assertTrue(st.version)
        self.assertEqual({s.rpc for s in st.streams},
                         {"StreamScans", "StreamLegClusters", "StreamTracks", "StreamTargetLock",
                          "StreamVelocitySetpoints"})

    def test_scans(self):
        frames = first(self.perception.StreamScans(ppb.StreamScansRequest()), 5)
        self.assertEqual(len(frames), 5)
        seqs = [f.sequence for f in frames]
        self.assertEqual(seqs, sorted(seqs))
        s = frames[-1]
        self.assertEqual(s.frame_id, "laser")
        self.assertEqual(len(s.ranges_m), 900)
        self.assertTrue(all(math.isnan(r) or r > 0 for r in s.ranges_m))

    def test_leg_clusters_in_the_base_frame(self):
        req = ppb.StreamLegClustersRequest(frame=streams_pb2.FRAME_BASE, legs_only=True)
        frames = first(self.perception.StreamLegClusters(req), 10)
        self.assertEqual(len(frames), 10)
        self.assertTrue(all(f.frame_id == "base_link" for f in frames))
        clusters = [c for f in frames for c in f.clusters]
        self.assertTrue(clusters, "the simulation has people: some clusters are legs")
        self.assertTrue(all(c.is_leg and 0 <= c.score <= 1 for c in clusters))

    def test_tracks_and_rate_limit(self):
        start = time.monotonic()
        frames = first(self.perception.StreamTracks(ppb.StreamTracksRequest(max_rate_hz=5)), 6)
        elapsed = time.monotonic() - start
        self.assertEqual(len(frames), 6)
        # The writer's grid moves a whole 0.2 s interval per frame and takes a
        # frame at most a quarter interval early, so 6 frames span at least
        # 0.75 + 4 * 1 - 0.25 = 4.5 intervals (0.9 s) however late writes are.
        self.assertGreater(elapsed, 0.85)
        # At 20 scans/s the sequences skip about 3 of every 4 scans. Single
        # gaps shrink when a write is delayed (a loaded CI machine), so bound
        # the whole span: an unlimited stream would span 5.
        seqs = [f.sequence for f in frames]
        self.assertEqual(seqs, sorted(seqs))
        self.assertGreaterEqual(seqs[-1] - seqs[0], 10, seqs)

    def test_invalid_arguments_name_the_field(self):
        with self.assertRaises(grpc.RpcError) as e:
            first(self.perception.StreamScans(ppb.StreamScansRequest(max_rate_hz=-3)), 1)
        self.assertEqual(e.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("max_rate_hz", e.exception.details())
        # The field, machine-readable: google.rpc.BadRequest in the trailer.
        status, info, bad = rich_status(e.exception)
        self.assertIsNotNone(status, "no grpc-status-details-bin trailer")
        self.assertEqual(status.code, grpc.StatusCode.INVALID_ARGUMENT.value[0])
        self.assertEqual([v.field for v in bad.field_violations], ["max_rate_hz"])
        self.assertEqual((info.reason, info.domain), ("INVALID_FIELD", "legd.io"))
        with self.assertRaises(grpc.RpcError) as e:
            self.following.LockTarget(fpb.LockTargetRequest(), timeout=5)
        self.assertEqual(e.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
        self.assertEqual([v.field for v in rich_status(e.exception)[2].field_violations], ["target"])
        with self.assertRaises(grpc.RpcError) as e:
            self.following.LockTarget(fpb.LockTargetRequest(track_id=99999999), timeout=5)
        self.assertEqual(e.exception.code(), grpc.StatusCode.NOT_FOUND)
        _, info, _ = rich_status(e.exception)
        self.assertEqual(info.reason, "TRACK_NOT_FOUND")
        self.assertEqual(info.metadata["track_id"], "99999999")

    def test_scans_are_fed_only_to_an_ingest_source(self):
        # This legd runs the simulation: its source takes no client scans.
        with self.assertRaises(grpc.RpcError) as e:
            self.perception.PublishScans(iter([ppb.PublishScansRequest()]), timeout=5)
        self.assertEqual(e.exception.code(), grpc.StatusCode.FAILED_PRECONDITION)
        self.assertIn("--lidar=ingest://", e.exception.details())
        self.assertEqual(rich_status(e.exception)[1].reason, "NOT_INGEST_SOURCE")

    def test_lock_follow_stop_release(self):
        track = self.confirmed_track()
        lock = self.following.LockTarget(fpb.LockTargetRequest(track_id=track), timeout=5).lock
        self.assertEqual(lock.state, fpb.LOCK_STATE_LOCKED)
        self.assertEqual(lock.track_id, track)
        frames = first(self.following.StreamTargetLock(fpb.StreamTargetLockRequest(frame=streams_pb2.FRAME_ODOM)), 2)
        self.assertEqual(frames[-1].frame_id, "odom")
        self.assertTrue(self.following.SetFollowing(fpb.SetFollowingRequest(enabled=True), timeout=5).enabled)
        self.following.EmergencyStop(fpb.EmergencyStopRequest(reason="python test"), timeout=5)
        setpoints = first(self.following.StreamVelocitySetpoints(fpb.StreamVelocitySetpointsRequest()), 3)
        self.assertTrue(all(s.limit_reason == fpb.LIMIT_REASON_EMERGENCY_STOP and s.linear_mps == 0
                            for s in setpoints), setpoints)
        self.following.ClearEmergencyStop(fpb.ClearEmergencyStopRequest(), timeout=5)
        self.assertFalse(self.following.SetFollowing(fpb.SetFollowingRequest(enabled=False), timeout=5).enabled)
        released = self.following.ReleaseTarget(fpb.ReleaseTargetRequest(), timeout=5).lock
        self.assertEqual(released.state, fpb.LOCK_STATE_UNLOCKED)


if __name__ == "__main__":
    unittest.main()
