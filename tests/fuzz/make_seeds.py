#!/usr/bin/env python3
"""Writes the fuzzers' seed corpora into the build tree (never the repo):
the real R2000 captures from LEGD_DATA_DIR as single packets and as whole
streams, and device replies of every shape the driver parses."""
import os
import sys

out = sys.argv[1]
data = os.environ.get("LEGD_DATA_DIR", "../shared/data")
stream_dir = os.path.join(out, "r2000_stream_fuzzer")
reply_dir = os.path.join(out, "pfsdp_reply_fuzzer")
os.makedirs(stream_dir, exist_ok=True)
os.makedirs(reply_dir, exist_ok=True)
for name in ("dump_r2000_C.txt", "dump_r2000_C_large.txt"):
    with open(os.path.join(data, "r2000", name)) as f:
        packets = [bytes.fromhex(line.strip()) for line in f if line.strip()]
    for i, p in enumerate(packets[:4]):
        open(os.path.join(stream_dir, f"{name}.{i}"), "wb").write(p)
    open(os.path.join(stream_dir, f"{name}.stream"), "wb").write(b"".join(packets[:6]))
replies = [
    '{"error_code":0,"error_text":"success","protocol_name":"pfsdp","version_major":1,'
    '"version_minor":3,"commands":["get_protocol_info","request_handle_tcp"]}',
    '{"port":52712,"handle":"s1","error_code":0,"error_text":"success"}',
    '{"scan_frequency":"35","samples_per_scan":3600,"error_code":0,"error_text":"success"}',
    '{"error_code":210,"error_text":"value out of range"}',
]
for i, r in enumerate(replies):
    open(os.path.join(reply_dir, f"reply.{i}"), "w").write(r)
print(f"seeds in {out}")
