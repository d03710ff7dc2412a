#!/usr/bin/env python3
"""Writes seed inputs for the protocol fuzzer: one valid message of each
type (first byte: piece size)."""
import os
import struct
import sys


def frame(kind, payload):
    return struct.pack("<IHHI", 0x53565352, 1, kind, len(payload)) + payload


def string(text):
    return struct.pack("<H", len(text)) + text


seeds = {
    "hello": frame(1, string(b"token") + string(b"client") + b"\x00"),
    "config": frame(2, b"\x00" + struct.pack("<6I", 64, 64, 0, 0, 32, 32) + struct.pack("<HH", 0, 2) + string(b"libx264")),
    "tile": frame(3, struct.pack("<QHB4q", 7, 0, 1, 1, 2, 3, 4) + b"\x00\x00\x00\x01\x65"),
    "input": frame(4, struct.pack("<BBBfffI", 3, 1, 0, 0.5, 0.5, 0, 0)),
    "stats": frame(6, struct.pack("<H", 1) + string(b"fps") + struct.pack("<d", 60)),
    "bye": frame(7, string(b"bye")),
}
out = sys.argv[1]
os.makedirs(out, exist_ok=True)
for name, data in seeds.items():
    with open(os.path.join(out, name), "wb") as f:
        f.write(b"\x05" + data + frame(5, b""))
