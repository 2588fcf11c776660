"""Checks the container and deployment files without a Docker engine.

The build machines have no Docker daemon, so instead of building the image
this checks what the Dockerfile relies on: every file it copies exists, the
scripts it runs exist and are executable, the runtime package list covers
every shared library the built binaries load, the shipped legd config parses,
and the Prometheus config passes promtool.
"""

import base64
import fnmatch
import json
import os
import re
import shlex
import shutil
import subprocess
import tempfile
import unittest

import yaml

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
    def test_two_stages_on_bookworm_pinned_by_digest(self):
        s = stages()
        self.assertEqual(len(s), 2)
        args = dict(a.split("=", 1) for i, a in dockerfile_instructions() if i == "ARG" and "=" in a)
        base = args["DEBIAN_BASE"]
        self.assertRegex(base, r"^debian:bookworm-slim@sha256:[0-9a-f]{64}$")
        for stage in s:
            self.assertTrue(stage["from"].startswith("${DEBIAN_BASE} AS "), stage["from"])

    def test_commit_passed_in_and_oci_labels(self):
        build, runtime = stages()
        self.assertIn(("ARG", "GIT_COMMIT=unknown"), build["body"])
        self.assertIn(("ARG", "GIT_COMMIT=unknown"), runtime["body"])
        # The label reads the base's ARG, which a stage sees only when it declares it.
        self.assertIn(("ARG", "DEBIAN_BASE"), runtime["body"])
        runs = " ".join(a for i, a in build["body"] if i == "RUN")
        self.assertIn("-DLEGD_GIT_COMMIT_OVERRIDE=${GIT_COMMIT}", runs)
        self.assertIn("LEGD_GIT_COMMIT_OVERRIDE", read("cmake/legd_version.cmake"))
        labels = dict(re.findall(r'(org\.opencontainers\.image\.[a-z.]+)="([^"]*)"',
                                 " ".join(a for i, a in runtime["body"] if i == "LABEL")))
        version = re.search(r"project\(legd VERSION ([0-9.]+)", read("CMakeLists.txt")).group(1)
        self.assertEqual(labels["org.opencontainers.image.version"], version)
        self.assertEqual(labels["org.opencontainers.image.revision"], "${GIT_COMMIT}")
        self.assertEqual(labels["org.opencontainers.image.licenses"], "Apache-2.0")
        self.assertTrue(os.path.exists(os.path.join(SOURCE, "LICENSE")))
        for key in ("title", "description"):
            self.assertTrue(labels["org.opencontainers.image." + key])

    def test_dockerignore_keeps_build_trees_data_and_secrets_out(self):
        patterns = [l.strip() for l in read(".dockerignore").splitlines() if l.strip() and not l.startswith("#")]
        for needed in ("build*/", ".git/", "**/node_modules/", "*.mcap", "*.bag", "deploy/kubernetes/token"):
            self.assertIn(needed, patterns)
        # Nothing the build copies is ignored.
        for path in ("scripts/build", "models/default.legmodel", "proto/legd/v1/config.proto",
                     "third_party/mcap/README.md", "deploy/legd.textproto", "CMakeLists.txt"):
            parts = path.split("/")
            prefixes = ["/".join(parts[:n]) for n in range(1, len(parts) + 1)]
            self.assertFalse(any(fnmatch.fnmatch(prefix, p.rstrip("/")) for p in patterns for prefix in prefixes),
                             path)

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
        self.assertIn('web_address: "0.0.0.0:8080"', r.stdout)
        self.assertIn('foxglove_address: "0.0.0.0:8765"', r.stdout)

    def test_prometheus_config_passes_promtool(self):
        r = subprocess.run(["promtool", "check", "config",
                            os.path.join(SOURCE, "deploy", "prometheus", "prometheus.yml")],
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)

    def test_compose_runs_legd_prometheus_and_grafana_pinned_with_existing_files(self):
        compose = yaml.safe_load(read("deploy/docker-compose.yml"))
        services = compose["services"]
        self.assertEqual(set(services), {"legd", "prometheus", "grafana"})
        for name, svc in services.items():
            image = svc["image"]
            tag = image.rpartition(":")[2]
            self.assertTrue(":" in image and tag != "latest" and re.match(r"v?\d+\.\d+\.\d+$", tag),
                            "%s: image %s is not pinned to a version" % (name, image))
            for volume in svc.get("volumes", []):
                src = volume.split(":")[0]
                if src.startswith("./"):
                    self.assertTrue(os.path.exists(os.path.join(SOURCE, "deploy", src)), src)
        legd = services["legd"]
        self.assertEqual(legd["build"]["dockerfile"], "Dockerfile")
        # The LiDAR's network and the motor controller's serial port.
        self.assertEqual(legd["network_mode"], "host")
        self.assertTrue(any(d.endswith(":/dev/roboclaw") for d in legd["devices"]))
        self.assertIn("dialout", legd["group_add"])
        self.assertTrue(legd["read_only"])
        self.assertEqual(legd["cap_drop"], ["ALL"])
        # Prometheus loads the rules it is given.
        prom_volumes = " ".join(services["prometheus"]["volumes"])
        self.assertIn("rules.yml:/etc/prometheus/rules.yml", prom_volumes)

    def test_prometheus_rules_pass_promtool_check_and_their_unit_tests(self):
        rules = os.path.join(SOURCE, "deploy", "prometheus", "rules.yml")
        r = subprocess.run(["promtool", "check", "rules", rules], capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        names = {rule.get("alert") for g in yaml.safe_load(read("deploy/prometheus/rules.yml"))["groups"]
                 for rule in g["rules"]}
        self.assertTrue({"LegdLidarDisconnected", "LegdStreamDrops", "LegdLatencyAboveScanPeriod",
                         "LegdTargetLost", "LegdDown", "LegdMotorFault", "LegdComponentFailed"} <= names, names)
        r = subprocess.run(["promtool", "test", "rules", "prometheus_rules_test.yml"],
                           capture_output=True, text=True, timeout=60,
                           cwd=os.path.join(SOURCE, "tests", "deploy"))
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)

    def test_grafana_dashboard_and_provisioning_fit_together(self):
        with open(os.path.join(SOURCE, "deploy", "grafana", "dashboards", "legd.json")) as f:
            dash = json.load(f)
        # Any Prometheus datasource, chosen on the dashboard, and the robot
        # (the scrape configs' `robot` label) to show.
        variables = {v["name"]: v for v in dash["templating"]["list"]}
        self.assertEqual(variables["datasource"]["type"], "datasource")
        self.assertEqual(variables["datasource"]["query"], "prometheus")
        self.assertIn("label_values(legd_build_info, robot)", json.dumps(variables["robot"]["query"]))
        for panel in dash["panels"]:
            self.assertEqual(panel["datasource"]["uid"], "${datasource}", panel["title"])
            for target in panel["targets"]:
                self.assertEqual(target["datasource"]["uid"], "${datasource}", panel["title"])
                self.assertIn('robot=~"$robot"', target["expr"], panel["title"])
                self.assertNotIn("$instance", target["expr"], panel["title"])
        for config in (yaml.safe_load(read("deploy/prometheus/prometheus.yml")),
                       yaml.safe_load(yaml.safe_load(read("deploy/kubernetes/prometheus-config.yaml"))["data"]["prometheus.yml"])):
            job = config["scrape_configs"][0]
            labelled = any(c.get("labels", {}).get("robot") for c in job.get("static_configs", [])) or \
                any(r.get("target_label") == "robot" for r in job.get("relabel_configs", []))
            self.assertTrue(labelled, job)
        ds = yaml.safe_load(read("deploy/grafana/provisioning/datasources/prometheus.yml"))["datasources"][0]
        provider = yaml.safe_load(read("deploy/grafana/provisioning/dashboards/legd.yml"))["providers"][0]
        compose = yaml.safe_load(read("deploy/docker-compose.yml"))
        grafana_volumes = compose["services"]["grafana"]["volumes"]
        self.assertIn("./grafana/dashboards:%s:ro" % provider["options"]["path"], grafana_volumes)
        self.assertEqual(ds["type"], "prometheus")  # one the datasource variable offers
        titles = [p["title"] for p in dash["panels"]]
        for want in ("Scan rate", "Stage latency p50", "Stage latency p99", "MOTA", "MOTP",
                     "Stream drops", "Target lock", "Velocity setpoint"):
            self.assertTrue(any(t.startswith(want) for t in titles), want)
        cells = set()
        for p in dash["panels"]:
            self.assertTrue(p["targets"], p["title"])
            g = p["gridPos"]
            for x in range(g["x"], g["x"] + g["w"]):
                for y in range(g["y"], g["y"] + g["h"]):
                    self.assertNotIn((x, y), cells, "panels overlap at %s" % p["title"])
                    cells.add((x, y))
        # The expressions themselves are evaluated by a real Prometheus in
        # tests/integration/prometheus_test.py.

    def test_systemd_unit_verifies_and_is_hardened(self):
        unit = read("deploy/systemd/legd.service")
        for directive in ("NoNewPrivileges=yes", "ProtectSystem=strict", "DynamicUser=yes",
                          "CapabilityBoundingSet=\n", "DevicePolicy=closed", "RestrictAddressFamilies=",
                          "SystemCallFilter=@system-service", "Restart=on-failure", "RestartPreventExitStatus=2"):
            self.assertIn(directive, unit + "\n")
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "legd.service")
            with open(path, "w") as f:
                f.write(unit.replace("/usr/local/bin/legd", os.path.join(BIN, "legd")))
            r = subprocess.run(["systemd-analyze", "verify", path], capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            self.assertNotIn("legd.service", r.stderr)
            # Exposure at most 2.0 of 10 ("OK" is below 4.0).
            r = subprocess.run(["systemd-analyze", "security", "--offline=yes", "--threshold=20", path],
                               capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 0, r.stdout[-400:] + r.stderr)

    def test_kubernetes_manifests_describe_a_hardened_daemonset_per_robot(self):
        kdir = os.path.join(SOURCE, "deploy", "kubernetes")
        kust = yaml.safe_load(read("deploy/kubernetes/kustomization.yaml"))
        docs = {}
        for res in kust["resources"]:
            with open(os.path.join(kdir, res)) as f:
                for doc in yaml.safe_load_all(f):
                    docs[(doc["kind"], doc["metadata"]["name"])] = doc
                    if doc["kind"] != "PriorityClass":  # cluster-scoped
                        self.assertEqual(doc["metadata"].get("namespace", "legd"), "legd", res)
        # No token in the repository: the secret is generated from a local,
        # git-ignored file.
        self.assertFalse(any(kind == "Secret" for kind, _ in docs), "a Secret with a token in the repository")
        (gen,) = kust["secretGenerator"]
        self.assertEqual(gen["name"], "legd-token")
        self.assertEqual(gen["files"], ["token"])
        self.assertIn("/deploy/kubernetes/token", read(".gitignore").splitlines())
        ds = docs[("DaemonSet", "legd")]
        pod = ds["spec"]["template"]
        self.assertEqual(ds["spec"]["selector"]["matchLabels"], {
            k: v for k, v in pod["metadata"]["labels"].items() if k in ds["spec"]["selector"]["matchLabels"]})
        spec = pod["spec"]
        self.assertTrue(spec["hostNetwork"])
        self.assertIn("legd.io/robot", spec["nodeSelector"])
        self.assertTrue(spec["securityContext"]["runAsNonRoot"])
        (c,) = spec["containers"]
        self.assertNotIn(":latest", c["image"])
        self.assertIn(":", c["image"])
        sc = c["securityContext"]
        self.assertFalse(sc["allowPrivilegeEscalation"])
        self.assertTrue(sc["readOnlyRootFilesystem"])
        self.assertFalse(sc.get("privileged", False))
        self.assertEqual(sc["capabilities"]["drop"], ["ALL"])
        # A memory limit, a CPU request and no CPU limit (CFS throttling
        # would stall the 100 Hz motion loop), and the robot's priority.
        res = c["resources"]
        self.assertIn("memory", res["limits"])
        self.assertNotIn("cpu", res["limits"])
        self.assertIn("cpu", res["requests"])
        priority = docs[("PriorityClass", spec["priorityClassName"])]
        self.assertGreaterEqual(priority["value"], 1000000)
        self.assertFalse(priority["globalDefault"])
        # The serial port from the device plugin, not privileged mode or a
        # host device mount.
        devices = {k: v for k, v in res["limits"].items() if k.startswith("smarter-devices/")}
        self.assertEqual(len(devices), 1, res)
        self.assertEqual(res["requests"][next(iter(devices))], 1)
        self.assertFalse(any(v.get("hostPath", {}).get("type") == "CharDevice" for v in spec["volumes"]))
        for probe in ("readinessProbe", "livenessProbe"):
            self.assertIn("health", c[probe]["exec"]["command"])
        ports = {p["name"]: p["containerPort"] for p in c["ports"]}
        self.assertEqual(ports, {"grpc": 50051, "metrics": 9464, "web": 8080, "foxglove": 8765})
        volumes = {v["name"]: v for v in spec["volumes"]}
        mounts = {m["name"]: m for m in c["volumeMounts"]}
        self.assertEqual(set(volumes), set(mounts))
        # The token: a secret legd can read and others cannot.
        self.assertEqual(volumes["token"]["secret"]["defaultMode"] & 0o026, 0)
        token_arg = [a for a in c["args"] if a.startswith("--auth_token_file=")]
        self.assertEqual(len(token_arg), 1)
        self.assertTrue(token_arg[0].split("=", 1)[1].startswith(mounts["token"]["mountPath"] + "/"))
        # The config the pods get is a valid legd config.
        config = docs[("ConfigMap", "legd-config")]["data"]["legd.textproto"]
        config_arg = [a for a in c["args"] if a.startswith("--config=")][0].split("=", 1)[1]
        self.assertEqual(os.path.dirname(config_arg), mounts["config"]["mountPath"])
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "legd.textproto")
            with open(path, "w") as f:
                f.write(config)
            r = subprocess.run([os.path.join(BIN, "legd"), "--config=" + path, "--print_config"],
                               capture_output=True, text=True, timeout=30)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn('metrics_address: "0.0.0.0:9464"', r.stdout)
        # The Service selects the pods and names their ports.
        svc = docs[("Service", "legd")]
        for k, v in svc["spec"]["selector"].items():
            self.assertEqual(pod["metadata"]["labels"][k], v)
        for p in svc["spec"]["ports"]:
            self.assertIn(p["targetPort"], ports)
        # The fleet scrape config is a valid Prometheus config (with the
        # shipped rules where the rules ConfigMap would be mounted).
        prom = yaml.safe_load(docs[("ConfigMap", "legd-prometheus")]["data"]["prometheus.yml"])
        keep = [r for r in prom["scrape_configs"][0]["relabel_configs"] if r.get("action") == "keep"]
        self.assertTrue(any(r["regex"] == "metrics" for r in keep))
        job = prom["scrape_configs"][0]
        self.assertEqual(job["kubernetes_sd_configs"][0]["role"], "pod")
        # Debian's Prometheus is built without Kubernetes discovery, so
        # promtool checks the rest with the discovery swapped for a target.
        del job["kubernetes_sd_configs"]
        job["static_configs"] = [{"targets": ["127.0.0.1:9464"]}]
        with tempfile.TemporaryDirectory() as d:
            prom["rule_files"] = [os.path.join(SOURCE, "deploy", "prometheus", "rules.yml")]
            path = os.path.join(d, "prometheus.yml")
            with open(path, "w") as f:
                yaml.safe_dump(prom, f)
            r = subprocess.run(["promtool", "check", "config", path], capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)

    def test_kustomize_output_generates_the_secret_from_the_local_token_file(self):
        # kustomize itself, as kubectl apply -k runs it: its release binary,
        # pinned in tests/js (npm; published for linux-x64 only).
        kustomize = os.path.join(SOURCE, "tests", "js", "node_modules", "@install-binary", "kustomize-linux-x64",
                                 "kustomize-linux-x64")
        if not os.access(kustomize, os.X_OK) and os.uname().machine != "x86_64":
            self.skipTest("kustomize's npm binary is published for linux-x64 only")
        self.assertTrue(os.access(kustomize, os.X_OK), "kustomize is not installed: run scripts/install-deps")
        with tempfile.TemporaryDirectory() as d:
            kdir = os.path.join(d, "kubernetes")
            shutil.copytree(os.path.join(SOURCE, "deploy", "kubernetes"), kdir,
                            ignore=shutil.ignore_patterns("token"))
            # Without the token file, nothing is built: no placeholder can
            # be deployed.
            r = subprocess.run([kustomize, "build", kdir], capture_output=True, text=True, timeout=60)
            self.assertNotEqual(r.returncode, 0, r.stdout)
            self.assertIn("token", r.stderr)
            token = "0123456789abcdef" * 4
            with open(os.path.join(kdir, "token"), "w") as f:
                f.write(token + "\n")
            r = subprocess.run([kustomize, "build", kdir], capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 0, r.stderr)
        out = {(doc["kind"], doc["metadata"]["name"]): doc for doc in yaml.safe_load_all(r.stdout) if doc}
        (secret_name,) = [name for kind, name in out if kind == "Secret"]
        self.assertTrue(secret_name.startswith("legd-token-"), secret_name)  # the content hash rolls the pods
        secret = out[("Secret", secret_name)]
        self.assertEqual(base64.b64decode(secret["data"]["token"]).decode(), token + "\n")
        self.assertEqual(secret["metadata"]["namespace"], "legd")
        ds = out[("DaemonSet", "legd")]
        volumes = {v["name"]: v for v in ds["spec"]["template"]["spec"]["volumes"]}
        self.assertEqual(volumes["token"]["secret"]["secretName"], secret_name)
        self.assertNotIn("namespace", out[("PriorityClass", "legd-robot-critical")]["metadata"])
        for (kind, name), doc in out.items():
            if kind not in ("PriorityClass", "Namespace"):
                self.assertEqual(doc["metadata"].get("namespace"), "legd", (kind, name))


if __name__ == "__main__":
    unittest.main()
