#!/usr/bin/env python3
"""Reads a pebsim VTK XML file (.vtp or .vtr, ASCII or zlib-compressed appended binary) with the
standard library only, and prints one line per data array: name, type, components, tuples and the
sum of its values (repr, exact). Used by tests/io/*_writers_test.cpp."""
import struct
import sys
import xml.etree.ElementTree as ET
import zlib

FORMATS = {"Float64": "d", "Int64": "q", "Int32": "i"}


def read(path):
    data = open(path, "rb").read()
    at = data.find(b"<AppendedData")
    if at < 0:
        root = ET.fromstring(data)
        appended = b""
    else:
        # The raw bytes after '_' are not XML: parse the header alone, closed by hand.
        root = ET.fromstring(data[:at] + b"</VTKFile>")
        appended = data[data.index(b"_", at) + 1:]
    order = "<" if root.get("byte_order") == "LittleEndian" else ">"
    header = {"UInt64": "Q", "UInt32": "I"}[root.get("header_type", "UInt32")]
    hsize = struct.calcsize(header)
    compressed = root.get("compressor") == "vtkZLibDataCompressor"
    arrays = []
    for a in root.iter("DataArray"):
        kind = FORMATS[a.get("type")]
        if a.get("format") == "ascii":
            cast = float if kind == "d" else int
            values = [cast(t) for t in (a.text or "").split()]
        else:
            assert a.get("format") == "appended" and compressed
            p = int(a.get("offset"))
            nblocks, block, last = struct.unpack_from(order + 3 * header, appended, p)
            sizes = struct.unpack_from(order + nblocks * header, appended, p + 3 * hsize)
            q = p + (3 + nblocks) * hsize
            raw = b""
            for b, size in enumerate(sizes):
                chunk = zlib.decompress(appended[q:q + size])
                assert len(chunk) == (last if b == nblocks - 1 and last else block)
                raw += chunk
                q += size
            n = len(raw) // struct.calcsize(kind)
            values = list(struct.unpack(order + n * kind, raw))
        components = int(a.get("NumberOfComponents", "1"))
        arrays.append((a.get("Name"), a.get("type"), components, values))
    return arrays


def main():
    for name, kind, components, values in read(sys.argv[1]):
        total = 0.0
        for v in values:
            total += float(v)
        print(name, kind, components, len(values) // components, repr(total))


if __name__ == "__main__":
    main()
