"""Python stubs for legd's API, generated at test time from proto/ with protoc
and grpc_python_plugin (Debian's python3-grpcio runs them)."""

import os
import shutil
import subprocess
import sys

SOURCE = os.environ["LEGD_SOURCE_DIR"]
PROTOC = os.environ.get("LEGD_PROTOC", "/usr/bin/protoc")
PLUGIN = os.environ.get("LEGD_GRPC_PYTHON_PLUGIN", "/usr/bin/grpc_python_plugin")


def generate(work):
    """Generates the stubs under `work` and puts them on sys.path."""
    proto_root = os.path.join(SOURCE, "proto")
    files = [os.path.join(proto_root, "legd", "v1", f)
             for f in sorted(os.listdir(os.path.join(proto_root, "legd", "v1"))) if f.endswith(".proto")]
    # The health protocol under another path: generated as grpc/health/v1 it
    # would clash with the installed grpc package.
    health_root = os.path.join(work, "health_proto")
    os.makedirs(os.path.join(health_root, "health_check"))
    shutil.copy(os.path.join(proto_root, "grpc", "health", "v1", "health.proto"),
                os.path.join(health_root, "health_check", "health.proto"))
    files.append(os.path.join(health_root, "health_check", "health.proto"))
    out = os.path.join(work, "gen")
    os.makedirs(out)
    subprocess.run([PROTOC, "-I", proto_root, "-I", health_root, "--python_out", out, "--grpc_python_out", out,
                    "--plugin=protoc-gen-grpc_python=" + PLUGIN] + files, check=True)
    # protoc makes no __init__.py; Python 3 namespace packages need none.
    sys.path.insert(0, out)
