"""The real legd binary for the Python tests: quiet, on free loopback ports."""

import json
import os
import subprocess
import time


class Legd:
    """legd started with `args`; `address` is its gRPC listen address."""

    def __init__(self, work, bin_dir, args):
        config = os.path.join(work, "quiet.textproto")
        with open(config, "w") as f:
            f.write("heartbeat { period_s: 0 }\n")
        ready = os.path.join(work, "ready.json")
        self.log = open(os.path.join(work, "legd.log"), "w")
        self.process = subprocess.Popen(
            [os.path.join(bin_dir, "legd"), "--config=" + config, "--grpc_address=127.0.0.1:0",
             "--metrics_address=127.0.0.1:0", "--foxglove_address=127.0.0.1:0", "--ready_file=" + ready] + list(args),
            stdout=self.log, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + 20
        while not os.path.exists(ready):
            if self.process.poll() is not None or time.monotonic() > deadline:
                self.stop()
                raise RuntimeError("legd did not start; see " + self.log.name)
            time.sleep(0.05)
        with open(ready) as f:
            self.address = json.load(f)["grpc_address"]

    def stop(self):
        if self.process.poll() is None:
            self.process.terminate()
            self.process.wait(timeout=10)
        self.log.close()
