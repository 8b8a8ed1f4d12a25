#!/usr/bin/env python3
"""Median von Mises stress and plastic strain (mean, median, max) of the soil points of VTU
snapshots written by `landslide run` (binary appended-inline base64 arrays, UInt64 header).

    landslide run benchmarks/cases/mediterranean-2d.json --method sph --out /tmp/med-sph
    landslide run benchmarks/cases/mediterranean-2d.json --method mpm --out /tmp/med-mpm
    python3 benchmarks/results/mediterranean-2d-probes/snapshot_stats.py \
        /tmp/med-sph/vtk/snapshot_00040.vtu /tmp/med-mpm/vtk/snapshot_00040.vtu

Snapshot k is written at t = k s (output interval 1 s in the scene). Phase 0 is soil; SPH's
wall particles (another phase) are left out.
"""
import base64
import re
import statistics
import struct
import sys

FORMATS = {"Float64": "d", "Float32": "f", "UInt64": "Q", "Int64": "q", "UInt32": "I",
           "Int32": "i", "UInt16": "H", "UInt8": "B"}


def arrays(path):
    text = open(path).read()
    out = {}
    pattern = r'<DataArray type="(\w+)" Name="(\w+)" format="binary" NumberOfComponents="\d+">([^<]*)<'
    for kind, name, data in re.findall(pattern, text):
        raw = base64.b64decode(data.strip())
        nbytes = struct.unpack("<Q", raw[:8])[0]
        fmt = FORMATS[kind]
        out[name] = struct.unpack("<%d%s" % (nbytes // struct.calcsize(fmt), fmt), raw[8:8 + nbytes])
    return out


for path in sys.argv[1:]:
    a = arrays(path)
    soil = [i for i, p in enumerate(a["phase"]) if p == 0]
    vm = [a["von_mises"][i] for i in soil]
    ps = [a["plastic_strain"][i] for i in soil]
    print("%s: %d soil points, von Mises median %.0f Pa, plastic strain mean %.2f median %.2f max %.2f"
          % (path, len(soil), statistics.median(vm), statistics.mean(ps), statistics.median(ps), max(ps)))
