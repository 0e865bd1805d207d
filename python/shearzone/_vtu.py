"""Reads the particle snapshots (.vtu, and .pvtu in pieces) that shearzone writes.

Written here rather than taken from a VTK reader (meshio, vtk): those are not
among the package's dependencies (numpy, h5py, pandas, matplotlib), and the
files are one fixed layout of our own writer (src/io/vtu_writer.cpp): an
UnstructuredGrid with raw appended binary, little-endian, each array a UInt64
byte count followed by its bytes. Anything else is refused with the reason.
"""
import xml.etree.ElementTree as ET

import numpy as np

_DTYPES = {"Float64": "<f8", "Float32": "<f4", "Int64": "<i8", "Int32": "<i4", "UInt8": "u1", "UInt64": "<u8"}
_MARK = b"<AppendedData"


def read_layout(path):
    """{name: (dtype, components, absolute byte offset of the data)} of the
    appended arrays, and {name: value} of the ascii field data (TimeValue, lambda)."""
    with open(path, "rb") as fh:
        head = b""
        while _MARK not in head:
            chunk = fh.read(1 << 16)
            if not chunk:
                raise ValueError("%s: no <AppendedData> block (not a shearzone snapshot)" % path)
            head += chunk
    cut = head.index(_MARK)
    start = head.index(b"_", head.index(b">", cut)) + 1  # the data start after '_'
    parser = ET.XMLPullParser(events=("start", "end"))
    parser.feed(head[:cut])
    arrays, field_data = {}, {}
    for event, el in parser.read_events():
        if event == "start" and el.tag == "VTKFile":
            if el.get("byte_order", "LittleEndian") != "LittleEndian" or el.get("header_type") != "UInt64" \
                    or el.get("compressor"):
                raise ValueError("%s: only uncompressed little-endian files with UInt64 headers are read" % path)
        if event != "end" or el.tag != "DataArray":
            continue
        name, fmt = el.get("Name"), el.get("format")
        dtype = _DTYPES.get(el.get("type"))
        if dtype is None:
            raise ValueError("%s: array %s has unsupported type %s" % (path, name, el.get("type")))
        comps = int(el.get("NumberOfComponents", "1"))
        if fmt == "appended":
            arrays[name] = (dtype, comps, start + int(el.get("offset")))
        elif fmt == "ascii":
            vals = np.array((el.text or "").split(), dtype=dtype)
            field_data[name] = vals[0] if vals.size == 1 else vals
    return arrays, field_data


def read_array(path, entry):
    """One appended array as a numpy array ((N, comps) for vectors)."""
    dtype, comps, offset = entry
    nbytes = int(np.fromfile(path, dtype="<u8", count=1, offset=offset)[0])
    a = np.fromfile(path, dtype=dtype, count=nbytes // np.dtype(dtype).itemsize, offset=offset + 8)
    return a.reshape(-1, comps) if comps > 1 else a


def pieces(path):
    """The piece files (paths) a .pvtu lists, in its order (docs/mpi.md):
    their arrays, concatenated, are the snapshot's."""
    import os
    root = ET.parse(path).getroot()
    if root.get("type") != "PUnstructuredGrid":
        raise ValueError("%s: not a PUnstructuredGrid file" % path)
    out = [os.path.join(os.path.dirname(path), p.get("Source")) for p in root.iter("Piece")]
    if not out:
        raise ValueError("%s: lists no pieces" % path)
    return out
