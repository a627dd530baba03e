#!/usr/bin/python3
"""Independent check of our DSEC files with h5py + hdf5plugin (Debian python3-h5py, python3-hdf5plugin).

usage: h5py_crosscheck.py OURS_SEQ REF_DIR OUT_SEQ

OURS_SEQ  DSEC sequence folder written by the_sean's MakeDsecWriter (Blosc-zstd).
REF_DIR   the events as raw little-endian arrays: {left,right}_x.u16, _y.u16, _t_us.i64 (absolute
          microseconds), _p.u8, and t_offset.i64 (the writer's t_offset in microseconds).
OUT_SEQ   a DSEC folder written here with h5py from the reference arrays (hdf5plugin.Blosc zstd,
          another chunk size, t_offset of shape (1,) for the right camera) for the C++ reader.

Checks on OURS_SEQ (DSEC layout, datasets.md 1.1-1.3): dtypes u16/u16/u32/u8, ms_to_idx u64, t_offset
int64 scalar; the values bit-exact against REF_DIR; ms_to_idx[ms] == searchsorted(t, ms*1000) for
every ms up to one past the last event; filter 32001 with cd_values (2, 2, itemsize, chunk bytes, 5, 1, 5);
rectify_map (480, 640, 2) float32. Prints 'ok' and exits 0, else prints the first problem, exits 1.
"""
import os
import shutil
import sys

import h5py
import hdf5plugin
import numpy as np


def fail(msg):
    print(f"h5py cross-check FAILED: {msg}")
    sys.exit(1)


def load_ref(ref_dir, cam):
    def arr(name, dtype):
        return np.fromfile(os.path.join(ref_dir, f"{cam}_{name}"), dtype=dtype)

    return {"x": arr("x.u16", "<u2"), "y": arr("y.u16", "<u2"), "t_us": arr("t_us.i64", "<i8"), "p": arr("p.u8", "u1")}


def check_ours(path, ref, t_offset):
    with h5py.File(path, "r") as f:
        expected = {"events/x": np.uint16, "events/y": np.uint16, "events/t": np.uint32, "events/p": np.uint8,
                    "ms_to_idx": np.uint64}
        for name, dtype in expected.items():
            ds = f[name]
            if ds.dtype != np.dtype(dtype):
                fail(f"{path}: {name} has dtype {ds.dtype}, expected {np.dtype(dtype)}")
            if ds.ndim != 1:
                fail(f"{path}: {name} has shape {ds.shape}")
            filters = ds._filters
            if "32001" not in filters:
                fail(f"{path}: {name} is not Blosc-compressed (filters {filters})")
            cd = tuple(filters["32001"])
            want = (2, 2, ds.dtype.itemsize, ds.chunks[0] * ds.dtype.itemsize, 5, 1, 5)
            if cd != want:
                fail(f"{path}: {name} Blosc cd_values {cd}, expected {want}")
        toff = f["t_offset"]
        if toff.dtype != np.int64 or toff.shape != ():
            fail(f"{path}: t_offset has dtype {toff.dtype} shape {toff.shape}, expected int64 scalar")
        if int(toff[()]) != t_offset:
            fail(f"{path}: t_offset {int(toff[()])} != {t_offset}")
        x, y, t, p = (f[f"events/{k}"][:] for k in "xytp")
        ms = f["ms_to_idx"][:]
    if not (np.array_equal(x, ref["x"]) and np.array_equal(y, ref["y"]) and np.array_equal(p, ref["p"])):
        fail(f"{path}: x/y/p differ from the reference")
    if not np.array_equal(t.astype(np.int64) + t_offset, ref["t_us"]):
        fail(f"{path}: t + t_offset differs from the reference")
    n_ms = int(t[-1]) // 1000 + 2 if len(t) else 1
    if len(ms) != n_ms:
        fail(f"{path}: ms_to_idx has {len(ms)} entries, expected {n_ms}")
    want_ms = np.searchsorted(t, np.arange(n_ms, dtype=np.int64) * 1000, side="left")
    if not np.array_equal(ms, want_ms.astype(np.uint64)):
        bad = int(np.nonzero(ms != want_ms)[0][0])
        fail(f"{path}: ms_to_idx[{bad}] = {ms[bad]}, expected {want_ms[bad]}")


def check_rectify_map(path):
    with h5py.File(path, "r") as f:
        m = f["rectify_map"]
        if m.shape != (480, 640, 2) or m.dtype != np.float32:
            fail(f"{path}: rectify_map shape {m.shape} dtype {m.dtype}, expected (480, 640, 2) float32")
        a = m[:]
    # rectify_map[y, x] = (x_rect, y_rect): x_rect grows along a row, y_rect down a column.
    if not (np.all(np.diff(a[240, :, 0]) > 0) and np.all(np.diff(a[:, 320, 1]) > 0)):
        fail(f"{path}: rectify_map is not ordered [y, x] -> (x_rect, y_rect)")


def write_dsec(path, ref, t_offset, offset_shape_1):
    t_rel = (ref["t_us"] - t_offset).astype(np.uint32)
    n_ms = int(t_rel[-1]) // 1000 + 2 if len(t_rel) else 1
    ms = np.searchsorted(t_rel, np.arange(n_ms, dtype=np.int64) * 1000, side="left").astype(np.uint64)
    blosc = hdf5plugin.Blosc(cname="zstd", clevel=5, shuffle=hdf5plugin.Blosc.SHUFFLE)
    tmp = path + ".tmp"
    with h5py.File(tmp, "w") as f:
        for k, v in (("x", ref["x"]), ("y", ref["y"]), ("t", t_rel), ("p", ref["p"]), ("ms_to_idx", ms)):
            name = k if k == "ms_to_idx" else f"events/{k}"
            f.create_dataset(name, data=v, chunks=(max(1, min(10000, len(v))),), maxshape=(None,), **blosc)
        if offset_shape_1:
            f.create_dataset("t_offset", data=np.array([t_offset], dtype=np.int64))
        else:
            f.create_dataset("t_offset", data=np.int64(t_offset))
    os.replace(tmp, path)


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        sys.exit(2)
    ours, ref_dir, out = sys.argv[1:]
    t_offset = int(np.fromfile(os.path.join(ref_dir, "t_offset.i64"), dtype="<i8")[0])
    for cam in ("left", "right"):
        ref = load_ref(ref_dir, cam)
        check_ours(os.path.join(ours, "events", cam, "events.h5"), ref, t_offset)
        check_rectify_map(os.path.join(ours, "events", cam, "rectify_map.h5"))
        os.makedirs(os.path.join(out, "events", cam), exist_ok=True)
        write_dsec(os.path.join(out, "events", cam, "events.h5"), ref, t_offset, offset_shape_1=(cam == "right"))
        with h5py.File(os.path.join(ours, "events", cam, "rectify_map.h5"), "r") as f:
            rect = f["rectify_map"][:]
        with h5py.File(os.path.join(out, "events", cam, "rectify_map.h5"), "w") as f:
            f.create_dataset("rectify_map", data=rect)
    shutil.copytree(os.path.join(ours, "calibration"), os.path.join(out, "calibration"), dirs_exist_ok=True)
    print("ok")


if __name__ == "__main__":
    main()
