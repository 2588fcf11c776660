"""Checks the container and deployment files without a Docker engine.

The build machines have no Docker daemon, so instead of building the image
this checks what the Dockerfile relies on: every file it copies exists, the
scripts it runs exist and are executable, the runtime package list covers
every shared library the built binaries load, the shipped legd config parses,
and the Prometheus config passes promtool.
"""

import os
import re
import shlex
import subprocess
import unittest

SOURCE = os.environ.get("LEGD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.environ.get("LEGD_BIN_DIR", os.path.join(SOURCE, "build", "bin"))


def read(rel):
    with open(os.path.join(SOURCE, rel), encoding="utf-8") as f:
        return f.read()


def dockerfile_instructions():
    """(instruction, argument) pairs with line continuations joined."""
    text = re.sub(r"\\\n", " ", read("Dockerfile"))
    out = []
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        word, _, rest = line.partition(" ")
        out.append((word.upper(), rest.strip()))
    return out


def stages():
    """Instructions grouped by build stage."""
    result, current = [], None
    for ins, arg in dockerfile_instructions():
        if ins == "FROM":
            current = {"from": arg, "body": []}
            result.append(current)
        elif current is not None:
            current["body"].append((ins, arg))
    return result


def runtime_packages():
    return [l.strip() for l in read("deploy/runtime-packages.txt").splitlines()
            if l.strip() and not l.startswith("#")]


def packages_of(paths):
    """Maps each library path to the Debian package owning it (None if none).

    One dpkg -S call for all paths (it is slow per call); each path is also
    tried under its usrmerge alias, since dpkg may record /lib or /usr/lib."""
    aliases = {}
    for p in paths:
        alt = p[len("/usr"):] if p.startswith("/usr/lib/") else "/usr" + p
        aliases[p] = (p, alt)
    query = sorted({a for pair in aliases.values() for a in pair})
    r = subprocess.run(["dpkg", "-S"] + query, capture_output=True, text=True)
    owner = {}
    for line in r.stdout.splitlines():
        pkg, _, path = line.partition(": ")
        owner[path.strip()] = pkg.split(":")[0].strip()
    return {p: owner.get(a) or owner.get(b) for p, (a, b) in aliases.items()}


class DockerfileTest(unittest.TestCase):
    def test_two_stages_on_bookworm(self):
        s = stages()
        self.assertEqual(len(s), 2)
        for stage in s:
            self.assertTrue(stage["from"].startswith("debian:bookworm"), stage["from"])

    def test_copied_sources_exist(self):
        for ins, arg in dockerfile_instructions():
            if ins != "COPY" or arg.startswith("--from"):
                continue
            parts = shlex.split(arg)
            for src in parts[:-1]:
                if src == ".":
                    continue
                self.assertTrue(os.path.exists(os.path.join(SOURCE, src)), f"COPY {src} missing")

    def test_build_stage_runs_install_deps_and_build(self):
        build = stages()[0]
        runs = " ".join(a for i, a in build["body"] if i == "RUN")
        for script in ("scripts/install-deps", "scripts/build"):
            self.assertIn(script, runs)
            path = os.path.join(SOURCE, script)
            self.assertTrue(os.access(path, os.X_OK), f"{script} not executable")

    def test_runtime_stage_copies_built_binaries(self):
        runtime = stages()[1]
        copies = [a for i, a in runtime["body"] if i == "COPY" and a.startswith("--from=build")]
        joined = " ".join(copies)
        for binary in ("legd", "legctl"):
            self.assertIn(f"/build/bin/{binary}", joined)
            self.assertTrue(os.access(os.path.join(BIN, binary), os.X_OK), f"{binary} not built")

    def test_runtime_runs_as_fixed_non_root_uid_under_tini_with_healthcheck(self):
        body = dict((i, a) for i, a in stages()[1]["body"])
        user = body.get("USER", "")
        uid = user.split(":")[0]
        self.assertTrue(uid.isdigit() and int(uid) >= 1000, f"USER {user!r}")
        self.assertIn("/usr/bin/tini", body.get("ENTRYPOINT", ""))
        self.assertIn("legctl", body.get("HEALTHCHECK", ""))
        self.assertIn("health", body.get("HEALTHCHECK", ""))
        self.assertIn("/etc/legd/legd.textproto", body.get("CMD", "") + body.get("ENTRYPOINT", ""))
        self.assertIn("tini", runtime_packages())

    def test_runtime_packages_cover_every_linked_library(self):
        packages = set(runtime_packages())
        needed = {}
        for binary in ("legd", "legctl"):
            out = subprocess.run(["ldd", os.path.join(BIN, binary)], capture_output=True,
                                 text=True, check=True).stdout
            for line in out.splitlines():
                m = re.search(r"=>\s+(\S+)\s+\(", line) or re.match(r"\s*(/\S+)\s+\(", line)
                if m:
                    needed[os.path.realpath(m.group(1))] = binary
        self.assertGreater(len(needed), 5)
        owners = packages_of(list(needed))
        for path, binary in needed.items():
            pkg = owners[path]
            # A sanitizer build (scripts/test --sanitize=...) links its
            # runtime; the release image never carries one.
            if pkg and re.match(r"lib(asan|ubsan|tsan|lsan)\d", pkg):
                continue
            self.assertIsNotNone(pkg, f"{binary}: no package owns {path}")
            self.assertIn(pkg, packages, f"{binary} needs {path} from {pkg}")


class ShippedConfigTest(unittest.TestCase):
    def test_container_config_parses_and_binds_all_interfaces(self):
        r = subprocess.run([os.path.join(BIN, "legd"), "--config=" +
                            os.path.join(SOURCE, "deploy", "legd.textproto"), "--print_config"],
                           capture_output=True, text=True, timeout=30)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn('grpc_address: "0.0.0.0:50051"', r.stdout)
        self.assertIn('metrics_address: "0.0.0.0:9464"', r.stdout)

    def test_prometheus_config_passes_promtool(self):
        r = subprocess.run(["promtool", "check", "config",
                            os.path.join(SOURCE, "deploy", "prometheus", "prometheus.yml")],
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)

    def test_compose_runs_legd_and_prometheus_with_existing_files(self):
        text = read("deploy/docker-compose.yml")
        self.assertRegex(text, r"(?m)^  legd:")
        self.assertRegex(text, r"(?m)^  prometheus:")
        for src in re.findall(r"-\s+\./(\S+?):/", text):
            self.assertTrue(os.path.exists(os.path.join(SOURCE, "deploy", src)), src)
        self.assertIn("dockerfile: Dockerfile", text)


if __name__ == "__main__":
    unittest.main()
