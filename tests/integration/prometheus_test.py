"""A real Prometheus server scrapes legd, and its figures are legd-eval's.

legd replays a simulated run (exported by legd-sim as an annotated bag, so
legd-eval can score exactly the same frames) in real time for 20 s while
Debian's Prometheus scrapes it every second with the shipped recording and
alert rules. The test then asks Prometheus's HTTP API for MOTA, MOTP and the
latency quantiles, compares them with legd-eval on the same bag, and checks
that every expression of the shipped Grafana dashboard evaluates.
"""

import json
import math
import os
import shutil
import subprocess
import tempfile
import time
import unittest
import urllib.parse
import urllib.request

from legd_testing import free_port, wait_for

SOURCE = os.environ["LEGD_SOURCE_DIR"]
BIN = os.environ["LEGD_BIN_DIR"]
SCAN_PERIOD_S = 0.05


class PrometheusScrapesLegd(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="legd_prom_")
        cls.procs = []
        cls.bag = os.path.join(cls.dir, "sim_messy.bag")
        subprocess.run([os.path.join(BIN, "legd-sim"), "--scenario=messy_indoor", "--seed=3",
                        "--duration_seconds=20", "--bag=" + cls.bag],
                       check=True, capture_output=True, timeout=120)
        config = os.path.join(cls.dir, "quiet.textproto")
        with open(config, "w") as f:
            f.write("heartbeat { period_s: 0 }\n")
        ready = os.path.join(cls.dir, "ready.json")
        cls.legd_log = open(os.path.join(cls.dir, "legd.log"), "w")
        cls.legd = subprocess.Popen(
            [os.path.join(BIN, "legd"), "--config=" + config, "--grpc_address=127.0.0.1:0",
             "--metrics_address=127.0.0.1:0", "--web_address=127.0.0.1:0", "--foxglove_address=127.0.0.1:0", "--ready_file=" + ready, "--lidar=bag://" + cls.bag],
            stdout=cls.legd_log, stderr=subprocess.STDOUT)
        cls.procs.append(cls.legd)
        wait_for(lambda: os.path.exists(ready), 20, "legd to serve")
        with open(ready) as f:
            metrics_address = json.load(f)["metrics_address"]
        cls.prom_port = free_port()
        prom_config = os.path.join(cls.dir, "prometheus.yml")
        with open(prom_config, "w") as f:
            f.write("global:\n  scrape_interval: 1s\n  evaluation_interval: 1s\n"
                    "rule_files:\n  - %s\n"
                    "scrape_configs:\n  - job_name: legd\n    static_configs:\n"
                    "      - targets: ['%s']\n        labels: {robot: test-robot}\n" % (os.path.join(SOURCE, "deploy", "prometheus", "rules.yml"),
                                                   metrics_address))
        cls.prom_log = open(os.path.join(cls.dir, "prometheus.log"), "w")
        cls.prom = subprocess.Popen(
            ["/usr/bin/prometheus", "--config.file=" + prom_config,
             "--storage.tsdb.path=" + os.path.join(cls.dir, "tsdb"),
             "--web.listen-address=127.0.0.1:%d" % cls.prom_port, "--log.level=warn"],
            stdout=cls.prom_log, stderr=subprocess.STDOUT)
        cls.procs.append(cls.prom)
        wait_for(lambda: cls.try_query("up"), 30, "Prometheus to answer")
        # The bag plays for 20 s; remember a moment in the middle of it for
        # the rate-based latency quantiles, then wait for the end and two
        # more scrapes so the counters Prometheus holds are final.
        cls.mid_time = None
        start = time.time()

        def finished():
            r = cls.try_query('legd_component_state{component="source",state="stopped"}')
            if cls.mid_time is None and time.time() - start > 12:
                cls.mid_time = time.time()
            return r and float(r[0]["value"][1]) == 1
        wait_for(finished, 90, "the bag replay to end")
        time.sleep(3)

    @classmethod
    def tearDownClass(cls):
        for p in cls.procs:
            p.terminate()
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
        cls.legd_log.close()
        cls.prom_log.close()
        shutil.rmtree(cls.dir, ignore_errors=True)

    @classmethod
    def try_query(cls, expr, at=None):
        params = {"query": expr}
        if at is not None:
            params["time"] = "%.3f" % at
        url = "http://127.0.0.1:%d/api/v1/query?%s" % (cls.prom_port, urllib.parse.urlencode(params))
        try:
            with urllib.request.urlopen(url, timeout=5) as r:
                body = json.load(r)
        except OSError:
            return None
        if body.get("status") != "success":
            raise AssertionError("query %r failed: %s" % (expr, body))
        return body["data"]["result"]

    def value(self, expr, at=None):
        r = self.try_query(expr, at)
        self.assertTrue(r, "no result for " + expr)
        return float(r[0]["value"][1])

    def legd_eval(self):
        r = subprocess.run([os.path.join(BIN, "legd-eval"), "--dataset=bag://" + self.bag, "--json",
                            "--annotated=all"],
                           check=True, capture_output=True, text=True, timeout=300)
        return json.loads(r.stdout)

    def test_mota_and_motp_equal_legd_eval(self):
        e = self.legd_eval()
        self.assertEqual(self.value("legd_scans_total"), e["frames"])
        self.assertEqual(self.value("legd_mot_ground_truth_total"), e["gt"])
        self.assertGreater(e["gt"], 500, "the simulated run has people to score")
        mota_expr = ("1 - (legd_mot_misses_total + legd_mot_false_positives_total + legd_mot_id_switches_total)"
                     " / legd_mot_ground_truth_total")
        self.assertAlmostEqual(self.value(mota_expr), e["mota"], places=9)
        self.assertAlmostEqual(self.value("legd:mota:since_start"), e["mota"], places=9)
        self.assertAlmostEqual(self.value("legd:motp_meters:since_start"), e["motp_m"], places=9)

    def test_latency_quantiles_agree_with_legd_eval_and_stay_under_the_scan_period(self):
        self.assertIsNotNone(self.mid_time)
        e = self.legd_eval()
        median_s = e["median_ms_per_scan"] / 1000.0
        # legd-eval times segmentation + classification + tracking; the
        # daemon's end-to-end latency adds publishing: within about one
        # histogram bucket (the buckets step by 2-2.5x) of each other.
        p50 = self.value("histogram_quantile(0.5, sum by (le) (rate(legd_end_to_end_latency_seconds_bucket[10s])))",
                         self.mid_time)
        self.assertGreater(p50, median_s / 2.5)
        self.assertLess(p50, median_s * 2.5 + 1e-4)
        p99 = self.value("legd:end_to_end_latency_seconds:p99", self.mid_time)
        self.assertFalse(math.isnan(p99))
        self.assertLess(p99, SCAN_PERIOD_S, "p99 latency above the scan period")
        stage_p99 = self.try_query("legd:stage_latency_seconds:p99", self.mid_time)
        stages = {r["metric"]["stage"] for r in stage_p99}
        self.assertTrue({"segment", "classify", "track", "publish", "follow"} <= stages, stages)
        # No alert fired on a healthy run (a bag has no LiDAR connection metric).
        alerts = self.try_query('ALERTS{alertstate="firing"}')
        self.assertEqual([a["metric"]["alertname"] for a in alerts], [])

    def test_every_dashboard_expression_evaluates(self):
        with open(os.path.join(SOURCE, "deploy", "grafana", "dashboards", "legd.json")) as f:
            dashboard = json.load(f)
        exprs = [t["expr"] for p in dashboard["panels"] for t in p.get("targets", [])]
        self.assertGreaterEqual(len(exprs), 8)
        for expr in exprs:
            # Grafana's $__rate_interval is at least four scrape intervals.
            q = expr.replace("$__rate_interval", "10s").replace("$robot", ".*")
            result = self.try_query(q, self.mid_time)
            self.assertIsNotNone(result, expr)
            # A misspelt metric is an empty result, not an error: every panel
            # shows data except the live LiDAR's, which a bag replay has not.
            if "legd_lidar_" not in expr:
                self.assertTrue(result, "no data for dashboard expression " + expr)


if __name__ == "__main__":
    unittest.main()
