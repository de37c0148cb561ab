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
from typing import Any, Union

import numpy as np

from . import _core

__all__ = ["Geometry", "read", "MAGIC", "FORMAT_VERSION"]

MAGIC = b"tethys-geometry\n"
FORMAT_VERSION: int = _core.geometry_format_version  # the header's "version" this reads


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


def read(path: Union[str, "os.PathLike[str]"]) -> Geometry:
    """Reads a geometry file, or DIR/geometry.bin (else DIR/geometry.bin.partial, a run still
    going or killed) of a run directory. ValueError if it is not a geometry file of this
    version or its header does not describe its records (the C++ reader's checks, the one
    reader of the format). The records are mapped from the file, not read into memory: a run of
    any length opens at once, and a field is read when it is used."""
    p = os.fspath(path)
    if os.path.isdir(p):
        for name in ("geometry.bin", "geometry.bin.partial"):
            if os.path.isfile(os.path.join(p, name)):
                p = os.path.join(p, name)
                break
        else:
            raise FileNotFoundError(f"{p}: no geometry.bin (was the run made with "
                                    "simulation.geometry_points: 0?)")
    layout = _core.geometry_layout(p)
    header: Any = json.loads(layout["header_json"])
    size, count = layout["record_doubles"], layout["count"]
    if count == 0:
        records = np.empty((0, size), dtype="<f8")
    else:
        records = np.memmap(p, dtype="<f8", mode="r", offset=layout["data_offset"],
                            shape=(count, size))
    return Geometry(header, records, layout["partial_record"], p)
