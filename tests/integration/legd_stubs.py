"""Python stubs for legd's API, generated at test time from proto/ with protoc
and grpc_python_plugin (Debian's python3-grpcio runs them)."""

import os
import shutil
import subprocess
import sys

SOURCE = os.environ["LEGD_SOURCE_DIR"]
PROTOC = os.environ.get("LEGD_PROTOC", "/usr/bin/protoc")
PLUGIN = os.environ.get("LEGD_GRPC_PYTHON_PLUGIN", "/usr/bin/grpc_python_plugin")
# google/rpc/status.proto and error_details.proto, from Debian's googleapis
# package (the error details legd's errors carry).
GOOGLEAPIS = os.environ.get("LEGD_GOOGLEAPIS_DIR", "/usr/share/gocode/src/github.com/gogo/googleapis")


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
    # google.rpc beside the installed google.protobuf: both are portions of
    # the `google` namespace package.
    subprocess.run([PROTOC, "-I", GOOGLEAPIS, "--python_out", out,
                    os.path.join(GOOGLEAPIS, "google", "rpc", "status.proto"),
                    os.path.join(GOOGLEAPIS, "google", "rpc", "error_details.proto")], check=True)
    # protoc makes no __init__.py; Python 3 namespace packages need none.
    sys.path.insert(0, out)


def rich_status(error):
    """The google.rpc.Status of a grpc.RpcError's `grpc-status-details-bin`
    trailer (what grpcio-status's rpc_status.from_call reads), and the
    ErrorInfo and BadRequest among its details; (None, None, None) without
    one. Call after generate()."""
    from google.rpc import error_details_pb2, status_pb2
    raw = dict(error.trailing_metadata() or ()).get("grpc-status-details-bin")
    if raw is None:
        return None, None, None
    status = status_pb2.Status.FromString(raw)
    info, bad = None, None
    for any_ in status.details:
        if any_.Is(error_details_pb2.ErrorInfo.DESCRIPTOR):
            info = error_details_pb2.ErrorInfo()
            any_.Unpack(info)
        elif any_.Is(error_details_pb2.BadRequest.DESCRIPTOR):
            bad = error_details_pb2.BadRequest()
            any_.Unpack(bad)
    return status, info, bad
