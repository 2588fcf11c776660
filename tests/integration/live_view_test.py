"""The live view in a real browser: headless Chromium driven over WebDriver.

legd runs its built-in simulation; the test opens the page, waits for live
data, checks through the page's own state that the tracks it draws are the
ones StreamTracks delivers for the same scans and that they keep updating,
clicks a drawn track and sees the lock in StreamTargetLock, and saves a
screenshot as a test artifact (LEGD_ARTIFACT_DIR).
"""

import base64
import json
import os
import re
import shutil
import socket
import subprocess
import tempfile
import threading
import time
import unittest
import urllib.error
import urllib.request

import legd_stubs
from legd_testing import free_port, wait_for

BIN = os.environ["LEGD_BIN_DIR"]
ARTIFACTS = os.environ.get("LEGD_ARTIFACT_DIR", tempfile.gettempdir())
WORK = tempfile.mkdtemp(prefix="legd_web_")
legd_stubs.generate(WORK)
import grpc  # noqa: E402
from google.protobuf import json_format  # noqa: E402
from legd.v1 import following_service_pb2 as fpb, following_service_pb2_grpc as fgrpc  # noqa: E402
from legd.v1 import perception_service_pb2 as ppb, perception_service_pb2_grpc as pgrpc  # noqa: E402
from legd.v1 import streams_pb2  # noqa: E402

CHROME_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
               "--disable-background-networking", "--disable-component-update", "--disable-sync",
               "--window-size=1280,800"]


class WebDriver:
    """The few W3C WebDriver commands the test needs, over plain HTTP."""

    def __init__(self, port, user_data_dir):
        self.base = "http://127.0.0.1:%d" % port
        caps = {"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {"binary": "/usr/bin/chromium",
                                   "args": CHROME_ARGS + ["--user-data-dir=" + user_data_dir]}}}}
        self.session = self.call("POST", "/session", caps)["sessionId"]

    def call(self, method, path, body=None):
        data = json.dumps(body).encode() if body is not None else None
        req = urllib.request.Request(self.base + path, data=data, method=method,
                                     headers={"Content-Type": "application/json"})
        with urllib.request.urlopen(req, timeout=60) as r:
            reply = json.load(r)
        return reply.get("value")

    def s(self, method, path, body=None):
        return self.call(method, "/session/%s%s" % (self.session, path), body)

    def open(self, url):
        self.s("POST", "/url", {"url": url})

    def js(self, script, *args):
        return self.s("POST", "/execute/sync", {"script": script, "args": list(args)})

    def click_in(self, css, x, y):
        """A real pointer click at (x, y) CSS pixels from the element's top-left."""
        element = self.s("POST", "/element", {"using": "css selector", "value": css})
        ref = list(element.values())[0]
        rect = self.s("GET", "/element/%s/rect" % ref)
        # W3C pointer offsets are from the element's centre.
        dx, dy = int(round(x - rect["width"] / 2)), int(round(y - rect["height"] / 2))
        origin = {"element-6066-11e4-a52e-4f735466cecf": ref}
        self.s("POST", "/actions", {"actions": [{
            "type": "pointer", "id": "mouse", "parameters": {"pointerType": "mouse"},
            "actions": [{"type": "pointerMove", "duration": 0, "origin": origin, "x": dx, "y": dy},
                        {"type": "pointerDown", "button": 0}, {"type": "pointerUp", "button": 0}]}]})

    def screenshot(self, path):
        with open(path, "wb") as f:
            f.write(base64.b64decode(self.s("GET", "/screenshot")))

    def quit(self):
        try:
            self.call("DELETE", "/session/" + self.session)
        except OSError:
            pass


def page_secret(web):
    """The CSRF secret legd put in the page, as the page's script reads it."""
    with urllib.request.urlopen("http://%s/" % web, timeout=5) as r:
        return re.search(r'<meta name="legd-csrf" content="([0-9a-f]+)">', r.read().decode()).group(1)


def post(web, path, body, headers):
    req = urllib.request.Request("http://%s%s" % (web, path), data=body, method="POST", headers=headers)
    try:
        with urllib.request.urlopen(req, timeout=5) as r:
            return r.status, json.load(r)
    except urllib.error.HTTPError as e:
        return e.code, json.load(e)


class LiveViewInChromium(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.procs = []
        config = os.path.join(WORK, "quiet.textproto")
        with open(config, "w") as f:
            f.write("heartbeat { period_s: 0 }\n")
        ready = os.path.join(WORK, "ready.json")
        cls.log = open(os.path.join(WORK, "legd.log"), "w")
        cls.procs.append(subprocess.Popen(
            [os.path.join(BIN, "legd"), "--config=" + config, "--grpc_address=127.0.0.1:0",
             "--metrics_address=127.0.0.1:0", "--web_address=127.0.0.1:0", "--foxglove_address=127.0.0.1:0", "--ready_file=" + ready],
            stdout=cls.log, stderr=subprocess.STDOUT))
        wait_for(lambda: os.path.exists(ready), 20, "legd to serve")
        with open(ready) as f:
            addresses = json.load(f)
        cls.web = addresses["web_address"]
        cls.metrics = addresses["metrics_address"]
        cls.channel = grpc.insecure_channel(addresses["grpc_address"])
        cls.perception = pgrpc.PerceptionStub(cls.channel)
        cls.following = fgrpc.FollowingStub(cls.channel)
        port = free_port()
        cls.driver_log = open(os.path.join(WORK, "chromedriver.log"), "w")
        cls.procs.append(subprocess.Popen(["/usr/bin/chromedriver", "--port=%d" % port],
                                          stdout=cls.driver_log, stderr=subprocess.STDOUT))

        def driver_up():
            try:
                with urllib.request.urlopen("http://127.0.0.1:%d/status" % port, timeout=2) as r:
                    return json.load(r)["value"]["ready"]
            except OSError:
                return False
        wait_for(driver_up, 30, "chromedriver")
        cls.browser = WebDriver(port, os.path.join(WORK, "chromium-profile"))
        cls.browser.open("http://%s/" % cls.web)

    @classmethod
    def tearDownClass(cls):
        cls.browser.quit()
        cls.channel.close()
        for p in cls.procs:
            p.terminate()
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
        cls.log.close()
        cls.driver_log.close()
        shutil.rmtree(WORK, ignore_errors=True)

    def page_frame(self):
        return self.browser.js(
            "const v = window.legdView; if (!v || !v.latest) return null;"
            "return {frames: v.frames, seq: v.latest.scan_sequence, connected: v.connected,"
            " tracks: v.latest.tracks.tracks};")

    def test_1_draws_the_tracks_stream_tracks_delivers_and_keeps_updating(self):
        wait_for(lambda: (self.page_frame() or {}).get("frames", 0) >= 20, 30, "live data in the page")
        # StreamTracks in the base frame, indexed by scan, while the page is sampled.
        by_scan = {}
        stop = threading.Event()
        stream = self.perception.StreamTracks(ppb.StreamTracksRequest(frame=streams_pb2.FRAME_BASE))

        def read():
            for frame in stream:
                by_scan[frame.scan_sequence] = frame
                if stop.is_set():
                    break
        reader = threading.Thread(target=read)
        reader.start()
        time.sleep(0.5)
        samples = []
        for _ in range(6):
            samples.append(self.page_frame())
            time.sleep(0.4)
        time.sleep(0.3)
        stop.set()
        stream.cancel()
        reader.join(timeout=5)
        seqs = [int(s["seq"]) for s in samples]
        self.assertEqual(seqs, sorted(seqs))
        self.assertGreater(seqs[-1] - seqs[0], 20, "the page stopped updating: %s" % seqs)
        compared = 0
        for s in samples:
            frame = by_scan.get(int(s["seq"]))
            if frame is None:
                continue
            compared += 1
            # The page's tracks are the stream's messages, field for field
            # and to the last bit (proto JSON prints doubles exactly).
            drawn = json_format.ParseDict({"tracks": s["tracks"]}, ppb.TrackFrame())
            self.assertEqual(list(drawn.tracks), list(frame.tracks), "scan %s" % s["seq"])
        self.assertGreaterEqual(compared, 4, "page scans %s not in the stream" % seqs)
        self.assertTrue(any(s["tracks"] for s in samples), "the simulation has people")

    def test_2_clicking_a_track_locks_it(self):
        # A confirmed track drawn inside the canvas, clear of the toolbar
        # (people near the room's walls can be off screen at the default zoom).
        visible_track = (
            "const v = window.legdView, c = document.getElementById('canvas');"
            "if (!v.drawn) return null;"
            "for (const t of v.drawn.tracks.tracks) {"
            "  if (t.state !== 'TRACK_STATE_CONFIRMED') continue;"
            "  const p = v.screenOf(t.x_m, t.y_m);"
            "  if (p.x > 20 && p.x < c.clientWidth - 20 && p.y > 50 && p.y < c.clientHeight - 20)"
            "    return {id: t.id, sx: p.x, sy: p.y};"
            "}"
            "return null;")

        def paused_on_a_visible_track():
            # Pause drawing so the track stays where the click lands.
            self.browser.js("window.legdView.paused = false;")
            time.sleep(0.1)
            self.browser.js("window.legdView.paused = true;")
            return self.browser.js(visible_track)
        # A track drawn a moment ago may have ended by the time the click
        # reaches legd, which then rightly answers 404 (no such confirmed
        # person): the user clicks again, and so does the test, on a track
        # drawn now (seen under load, with short-lived early tracks).
        deadline = time.monotonic() + 60
        while True:
            track = wait_for(paused_on_a_visible_track, 30, "a confirmed track on screen")
            self.browser.js("window.legdView.lastControl = null;")
            self.browser.click_in("#canvas", track["sx"], track["sy"])
            control = wait_for(lambda: self.browser.js("return window.legdView.lastControl || null;"), 10,
                               "the page's lock request")
            self.assertEqual(control["path"], "/api/lock")
            if control["status"] != 404 or time.monotonic() > deadline:
                break
        self.assertTrue(control["reply"]["ok"], control)
        lock = next(iter(self.following.StreamTargetLock(fpb.StreamTargetLockRequest(), timeout=10)))
        # The lock holds the clicked track; by the first frame the person may
        # already be hidden behind another for a scan or two (OCCLUDED keeps
        # the lock and its track id; seen on a loaded machine).
        self.assertIn(lock.state, (fpb.LOCK_STATE_LOCKED, fpb.LOCK_STATE_OCCLUDED), lock)
        self.assertEqual(str(lock.track_id), track["id"])
        self.browser.js("window.legdView.paused = false;")
        # The lock shows on the page too.
        wait_for(lambda: self.browser.js("return window.legdView.latest.lock.track_id;") == track["id"], 10,
                 "the lock on the page")

    def test_3_screenshot(self):
        wait_for(lambda: self.browser.js("return window.legdView.latest.lock.state;") == "LOCK_STATE_LOCKED", 10,
                 "the lock to be drawn")
        time.sleep(0.5)
        os.makedirs(ARTIFACTS, exist_ok=True)
        path = os.path.join(ARTIFACTS, "live_view.png")
        self.browser.screenshot(path)
        with open(path, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertGreater(os.path.getsize(path), 20000, "a blank page would be tiny")

    def test_4_a_stalled_browser_does_not_slow_the_others(self):
        # The page's own rate first, on this machine under its present load.
        start = self.browser.js("return window.legdView.frames;")
        time.sleep(3)
        baseline_hz = (self.browser.js("return window.legdView.frames;") - start) / 3
        self.assertGreater(baseline_hz, 20 * 0.3, "the page is drawing the 20 Hz stream")
        # A WebSocket client that completes the handshake and never reads,
        # with a tiny receive window so legd's writes to it soon block.
        # It opens the stream as the page does, with a ticket.
        status, reply = post(self.web, "/api/stream-ticket", b"{}",
                             {"X-Legd-Request": "1", "X-Legd-Csrf": page_secret(self.web)})
        self.assertEqual(status, 200, reply)
        host, port = self.web.rsplit(":", 1)
        stalled = socket.socket()
        stalled.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 2048)
        stalled.connect((host, int(port)))
        stalled.sendall(("GET /ws?ticket=%s HTTP/1.1\r\nHost: %s\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                         "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n"
                         % (reply["ticket"], self.web)).encode())
        self.assertIn(b"101", stalled.recv(12))

        def dropped():
            with urllib.request.urlopen("http://%s/metrics" % self.metrics, timeout=5) as r:
                for line in r.read().decode().splitlines():
                    if line.startswith("legd_web_frames_dropped_total"):
                        return float(line.split()[1])
            return 0.0
        before = self.browser.js("return window.legdView.frames;")
        time.sleep(6)
        after = self.browser.js("return window.legdView.frames;")
        # Its writes block once the socket buffers are full; frames for it
        # are then replaced in its slot (dropped), and nobody else waits.
        wait_for(lambda: dropped() > 0, 20, "frames for the stalled browser to be dropped")
        stalled.close()
        # The page kept its rate. A broadcast blocked on the stalled socket
        # would stop it; the margin is for the load changing meanwhile (on a
        # loaded machine the page drew 14 Hz where it draws 20).
        self.assertGreater(after - before, 6 * baseline_hz * 0.6,
                           "the page slowed down with a stalled browser beside it (%.1f Hz before)" % baseline_hz)
    def test_5_controls_refuse_malformed_bodies_and_survive_them(self):
        page = {"X-Legd-Request": "1", "X-Legd-Csrf": page_secret(self.web)}

        def control(path, body, headers=page):
            return post(self.web, path, body, headers)
        self.assertEqual(control("/api/lock", b'{"nearest": "yes"}')[0], 400)
        self.assertEqual(control("/api/lock", b'{"track_id": -3}')[0], 400)
        self.assertEqual(control("/api/follow", b'{"enabled": 1}')[0], 400)
        self.assertEqual(control("/api/lock", b"not json")[0], 400)
        self.assertEqual(control("/api/nothing", b"{}")[0], 404)
        # No X-Legd-Request header: a cross-site form could send this.
        self.assertEqual(control("/api/release", b"{}", {"X-Legd-Csrf": page["X-Legd-Csrf"]})[0], 403)
        # No secret from the page: any other page could send this.
        self.assertEqual(control("/api/release", b"{}", {"X-Legd-Request": "1"})[0], 403)
        # A page under a name of its own that resolves to legd (DNS rebinding).
        self.assertEqual(control("/api/release", b"{}", dict(page, Host="evil.example"))[0], 403)
        # A reason of the wrong type still stops the robot, and is then
        # reported as the RPC reports a bad field.
        status, reply = control("/api/estop", b'{"reason": 5}')
        self.assertEqual(status, 400)
        self.assertTrue(reply["emergency_stop"])
        self.assertEqual(control("/api/estop/clear", b"{}")[0], 200)
        with urllib.request.urlopen("http://%s/" % self.web, timeout=5) as r:
            self.assertEqual(r.status, 200)


if __name__ == "__main__":
    unittest.main()
