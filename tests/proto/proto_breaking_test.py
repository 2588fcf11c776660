"""The API's breaking-change check: buf breaking against the released image.

Runs the pinned buf (tests/js) on proto/ against the newest
proto/released/legd-*.binpb, and checks that the check itself fails on a
copy of the protos with a field removed, so a check that cannot fail is
caught too.
"""

import glob
import hashlib
import os
import re
import shutil
import subprocess
import tempfile
import unittest

SOURCE = os.environ.get("LEGD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BUF = os.path.join(SOURCE, "tests", "js", "node_modules", ".bin", "buf")
# A released image never changes (a new release adds its own): the check
# would otherwise follow the protos and guard nothing.
RELEASED = {
    "legd-0.1.0.binpb": "9ea4f3cef40313fdf65f16e1e6a108d685c62c1fb069ae0fba780119b579f9df",
}


def newest_release():
    def version(path):
        return tuple(int(x) for x in re.search(r"legd-([0-9.]+)\.binpb$", path).group(1).split("."))
    images = glob.glob(os.path.join(SOURCE, "proto", "released", "legd-*.binpb"))
    return max(images, key=version) if images else None


def breaking(proto_dir, against):
    with tempfile.TemporaryDirectory() as cache:  # buf's cache in the test's own folder
        return subprocess.run([BUF, "breaking", proto_dir, "--against", against], capture_output=True, text=True,
                              timeout=120, env=dict(os.environ, BUF_CACHE_DIR=cache))


class ProtoBreakingTest(unittest.TestCase):
    def setUp(self):
        self.assertTrue(os.access(BUF, os.X_OK), "buf is not installed: run scripts/install-deps")
        self.release = newest_release()
        self.assertIsNotNone(self.release, "no released API image in proto/released/")

    def test_released_images_are_frozen(self):
        images = sorted(os.path.basename(p) for p in glob.glob(os.path.join(SOURCE, "proto", "released", "*.binpb")))
        self.assertEqual(images, sorted(RELEASED), "a released image added or removed: list it in RELEASED")
        for name, digest in RELEASED.items():
            with open(os.path.join(SOURCE, "proto", "released", name), "rb") as f:
                self.assertEqual(hashlib.sha256(f.read()).hexdigest(), digest,
                                 "%s changed: a released API image is never rewritten" % name)

    def test_the_api_keeps_every_released_field_and_name(self):
        r = breaking(os.path.join(SOURCE, "proto"), self.release)
        self.assertEqual(r.returncode, 0, "breaking changes against %s:\n%s%s" % (
            os.path.basename(self.release), r.stdout, r.stderr))

    def test_the_check_fails_on_a_removed_field_and_a_renamed_one(self):
        with tempfile.TemporaryDirectory() as d:
            copy = os.path.join(d, "proto")
            shutil.copytree(os.path.join(SOURCE, "proto"), copy, ignore=shutil.ignore_patterns("released"))
            path = os.path.join(copy, "legd", "v1", "daemon.proto")
            with open(path) as f:
                text = f.read()
            self.assertIn("  uint64 track_id = 2;\n", text)
            with open(path, "w") as f:
                f.write(text.replace("  uint64 track_id = 2;\n", ""))
            r = breaking(copy, self.release)
            self.assertNotEqual(r.returncode, 0, r.stdout + r.stderr)
            self.assertIn("track_id", r.stdout + r.stderr)
            with open(path, "w") as f:
                f.write(text.replace("  uint64 track_id = 2;\n", "  uint64 locked_track_id = 2;\n"))
            r = breaking(copy, self.release)
            self.assertNotEqual(r.returncode, 0, r.stdout + r.stderr)


if __name__ == "__main__":
    unittest.main()
