"""Streams large arrays into a VTK XML file as inline base64 ("binary") data.

Why inline and not raw appended data: Debian bookworm's expat
(2.5.0-1+deb12u5) carries expat 2.6's reparse deferral, with which ParaView
5.11's VTK no longer finds the <AppendedData> section (VTK issue 19258, fixed
in VTK 9.3.1): any appended file over a few KB fails with "not well-formed
(invalid token)", also those VTK writes itself. Inline base64 parses.

The layout is known before any value exists: each array's text is
4 * ceil((8 + nbytes) / 3) characters (a UInt64 byte count, then the values,
one base64 stream). Values can therefore arrive chunk by chunk, for all
arrays in turn, and go straight to their place in the file.
"""
import base64

import numpy as np


class ArraySlot:
    """Place holder for one DataArray's base64 text in a skeleton."""

    def __init__(self, name, nbytes):
        self.name, self.nbytes = name, int(nbytes)
        self.chars = 4 * ((8 + self.nbytes + 2) // 3)


class InlineBinaryWriter:
    """`parts` alternates XML text (str) and ArraySlot; write() appends bytes
    to a slot's stream, close() flushes the last partial groups and checks
    every slot got exactly its byte count."""

    def __init__(self, path, parts):
        self.f = open(path, "wb")
        self.pos, self.carry, self.done = {}, {}, {}
        offset = 0
        for part in parts:
            if isinstance(part, ArraySlot):
                self.pos[part.name] = offset
                self.carry[part.name] = np.uint64(part.nbytes).tobytes()  # the header
                self.done[part.name] = (part, 0)
                self.f.seek(offset + part.chars)
                offset += part.chars
            else:
                text = part.encode("ascii")
                self.f.seek(offset)
                self.f.write(text)
                offset += len(text)
        self.size = offset

    def write(self, name, data):
        data = self.carry[name] + memoryview(np.ascontiguousarray(data)).cast("B").tobytes()
        whole = len(data) - len(data) % 3  # base64 groups of 3 bytes stay aligned
        text = base64.b64encode(data[:whole])
        self.f.seek(self.pos[name])
        self.f.write(text)
        self.pos[name] += len(text)
        self.carry[name] = data[whole:]
        slot, written = self.done[name]
        self.done[name] = (slot, written + whole)

    def close(self):
        for name, (slot, written) in self.done.items():
            tail = self.carry[name]
            if tail:
                self.f.seek(self.pos[name])
                self.f.write(base64.b64encode(tail))
            if written + len(tail) != 8 + slot.nbytes:
                raise ValueError("%s: %d bytes written, %d declared" % (name, written + len(tail) - 8, slot.nbytes))
        self.f.close()


def decode_inline(text):
    """(byte count from the header, values as bytes) of one inline DataArray."""
    raw = base64.b64decode("".join(text.split()))
    return int(np.frombuffer(raw[:8], "<u8")[0]), raw[8:]
