"""docs/api-reference.md is what scripts/api-reference makes of the protos now."""

import difflib
import os
import subprocess
import tempfile
import unittest

SOURCE = os.environ.get("LEGD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


class ApiReferenceTest(unittest.TestCase):
    def test_the_committed_reference_matches_the_protos(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "api-reference.md")
            r = subprocess.run([os.path.join(SOURCE, "scripts", "api-reference"), "--out", out],
                               capture_output=True, text=True, timeout=120)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(out, encoding="utf-8") as f:
                fresh = f.read()
        with open(os.path.join(SOURCE, "docs", "api-reference.md"), encoding="utf-8") as f:
            committed = f.read()
        diff = "".join(difflib.unified_diff(committed.splitlines(True), fresh.splitlines(True),
                                            "docs/api-reference.md", "regenerated", n=1))
        self.assertEqual(committed, fresh, "run scripts/api-reference:\n" + diff[:4000])
        # Every service and the fields' ranges are there.
        for name in ("Daemon (service)", "Perception (service)", "Following (service)", "Checked: range"):
            self.assertIn(name, fresh)


if __name__ == "__main__":
    unittest.main()
