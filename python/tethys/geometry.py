"""The geometry file of a run (``geometry.bin``, docs/scenario.md "Geometry") as numpy arrays::

    import tethys.geometry
    g = tethys.geometry.read("out/stss-3body-stationkeeping")      # a run directory or the file
    g.time_s                                   # (records,)
    g["body_position_m"]                       # (records, bodies, 3), orbital axes, from the CM
    g["tether_points_m"][:, 0, :, :]           # the first tether's points (records, points, 3)
    g.header["bodies"][0]["name"]

The file is a 16-byte magic ``tethys-geometry\\n``, the header's length as a little-endian uint64,
the header (JSON), then records of ``record_doubles`` little-endian doubles. A file cut short by a
run that was killed holds its complete records; a trailing partial record is dropped
(``partial_record`` says so).
"""
from __future__ import annotations

import json
import os
import struct
from typing import Any, Union

import numpy as np

__all__ = ["Geometry", "read", "MAGIC"]

MAGIC = b"tethys-geometry\n"
_VERSION = 1
_MAX_HEADER_BYTES = 64 << 20


class Geometry:
    """The records of a geometry file: ``header`` (dict), ``fields`` (name -> array of shape
    (records, *shape)), ``time_s``, ``partial_record`` and ``path``. ``g[name]`` is a field."""

    def __init__(self, header: dict, records: np.ndarray, partial_record: bool, path: str):
        self.header = header
        self.path = path
        self.partial_record = partial_record
        self.fields: dict[str, np.ndarray] = {}
        count = records.shape[0]
        for f in header["fields"]:
            shape = tuple(int(s) for s in f["shape"])
            size = int(np.prod(shape, dtype=np.int64)) if shape else 1
            block = records[:, f["offset"]:f["offset"] + size]
            self.fields[f["name"]] = block.reshape((count,) + shape)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.fields[name]

    @property
    def time_s(self) -> np.ndarray:
        return self.fields["time_s"]

    def __len__(self) -> int:
        return len(self.time_s)

    def __repr__(self) -> str:
        return (f"tethys.geometry.Geometry({self.header.get('name')!r}, {len(self)} records, "
                f"{len(self.header.get('bodies', []))} bodies, "
                f"{len(self.header.get('tethers', []))} tethers)")


def _fail(path: str, why: str) -> None:
    raise ValueError(f"{path}: {why}")


def read(path: Union[str, "os.PathLike[str]"]) -> Geometry:
    """Reads a geometry file, or DIR/geometry.bin (else DIR/geometry.bin.partial, a run still
    going or killed) of a run directory. ValueError if it is not a geometry file of this
    version or its header does not describe its records."""
    p = os.fspath(path)
    if os.path.isdir(p):
        for name in ("geometry.bin", "geometry.bin.partial"):
            if os.path.isfile(os.path.join(p, name)):
                p = os.path.join(p, name)
                break
        else:
            raise FileNotFoundError(f"{p}: no geometry.bin (was the run made with "
                                    "simulation.geometry_points: 0?)")
    with open(p, "rb") as f:
        data = f.read()
    if len(data) < 24 or data[:16] != MAGIC:
        _fail(p, "not a tethys geometry file (no 'tethys-geometry' magic)")
    (header_bytes,) = struct.unpack("<Q", data[16:24])
    if header_bytes > _MAX_HEADER_BYTES or 24 + header_bytes > len(data):
        _fail(p, f"the header's length ({header_bytes} bytes) exceeds the file")
    try:
        header: Any = json.loads(data[24:24 + header_bytes].decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        _fail(p, f"the header is not JSON ({e})")
    if (not isinstance(header, dict) or header.get("format") != "tethys-geometry"
            or header.get("version") != _VERSION):
        _fail(p, f"not version {_VERSION} of the geometry format")
    size = header.get("record_doubles")
    if not isinstance(size, int) or size < 1:
        _fail(p, "record_doubles is not a positive count")
    for fld in header.get("fields", []):
        shape, offset = fld.get("shape"), fld.get("offset")
        if (not isinstance(shape, list) or not all(isinstance(s, int) and s >= 0 for s in shape)
                or not isinstance(offset, int) or offset < 0
                or offset + int(np.prod(shape, dtype=np.int64)) > size):
            _fail(p, f"field {fld.get('name')!r} lies outside the record")
    body = memoryview(data)[24 + header_bytes:]
    count = len(body) // (8 * size)
    records = np.frombuffer(body[:count * 8 * size], dtype="<f8").reshape(count, size)
    return Geometry(header, records, len(body) % (8 * size) != 0, p)
