"""NPZ files read and written an array at a time: the shape of an array from its header, and
the concatenation of several files' arrays along the member axis, streamed (numpy's ``.npy``
format is a header with the full shape, then the C-order data), so memory holds one array of
one file, never the whole."""

from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np


def npz_header(z, key: str) -> tuple[tuple[int, ...], np.dtype]:
    """Shape and dtype of array ``key`` of an open NPZ file (numpy's lazy ``NpzFile``), read
    from its ``.npy`` header without reading its data."""
    fmt = np.lib.format
    with z.zip.open(f"{key}.npy") as fh:
        version = fmt.read_magic(fh)
        shape, _, dtype = (fmt.read_array_header_1_0 if version == (1, 0) else fmt.read_array_header_2_0)(fh)
    return shape, dtype


def stream_concatenate(out: Path, parts: list[Path], keys: list[str], extra: dict[str, np.ndarray]) -> None:
    """Write ``out`` as an NPZ whose array ``k`` is the concatenation over ``parts`` (NPZ files)
    of their arrays ``k`` along axis 0, plus the ``extra`` arrays, reading one array of one part
    at a time (numpy's ``.npy`` format: a header with the full shape, then the C-order data)."""
    with zipfile.ZipFile(out, "w", compression=zipfile.ZIP_STORED, allowZip64=True) as zf:
        for name, arr in extra.items():
            with zf.open(f"{name}.npy", "w", force_zip64=True) as fh:
                np.lib.format.write_array(fh, np.asarray(arr), allow_pickle=False)
        for k in keys:
            shapes, dtype = [], None
            for p in parts:  # the headers first: the merged shape and dtype, no data read
                with np.load(p) as z:
                    shape_k, dtype_k = npz_header(z, k)
                shapes.append(shape_k)
                dtype = dtype_k if dtype is None else np.result_type(dtype, dtype_k)
            shape = (sum(s[0] for s in shapes),) + tuple(shapes[0][1:])
            with zf.open(f"{k}.npy", "w", force_zip64=True) as fh:
                np.lib.format.write_array_header_2_0(fh, {"descr": np.lib.format.dtype_to_descr(np.dtype(dtype)),
                                                          "fortran_order": False, "shape": shape})
                for p in parts:
                    with np.load(p) as z:
                        fh.write(memoryview(np.ascontiguousarray(z[k], dtype=dtype)).cast("B"))
