#!/usr/bin/python3
"""Writes pickles in the published layouts for the pickle reader's tests (Debian's python3-numpy and
python3-scipy), with .npy files of the values they must read back as.

Usage: write_test_pickles.py BODY.npz OUTDIR

  smpl_py2.pkl   the official SMPL model .pkl as Python 2 wrote it (protocol 2, str as BINSTRING bytes,
                 copy_reg/__builtin__ names, scipy.sparse.csc.csc_matrix, a chumpy.ch.Ch shapedirs), from BODY
  smpl_py3.pkl   the same, as Python 3 writes it (protocol 4, scipy.sparse._csc), J_regressor as CSR
  values.pkl     every supported dtype, big-endian, Fortran order, 0-d and empty arrays, numpy scalars,
                 nested containers, protocol 5; values.<key>.npy hold what each key must read as
  dip_py2.pkl    a DIP-IMU sequence (imu_acc (N,17,3), imu_ori (N,17,3,3), gt (N,72)) with NaN runs that
                 the official fill closes; dip_gap.pkl one it cannot (skipped); dip_missing_ori.pkl and
                 dip_16_sensors.pkl out of the layout
  object_array.pkl, os_system.pkl, chumpy_cycle.pkl, sparse_keys.pkl   must be refused
"""
import io
import os
import pickle
import struct
import sys

import numpy as np
import scipy.sparse


def throwaway_chumpy(outdir):
    """A stand-in `chumpy` package: Ch objects pickle their __dict__, the array under 'x', as chumpy does."""
    pkg = os.path.join(outdir, "pymods", "chumpy")
    os.makedirs(pkg, exist_ok=True)
    with open(os.path.join(pkg, "__init__.py"), "w") as f:
        f.write("from .ch import Ch\n")
    with open(os.path.join(pkg, "ch.py"), "w") as f:
        f.write(
            "class Ch(object):\n"
            "    def __init__(self, x):\n"
            "        self.x = x\n"
            "        self._dirty_vars = set()\n"
            "        self._itr = None\n"
            "        self._depends_on_deps = {}\n"
        )
    sys.path.insert(0, os.path.join(outdir, "pymods"))
    import chumpy  # noqa: E402

    return chumpy


class Py2Pickler(pickle._Pickler):
    """Protocol 2 as Python 2's cPickle wrote it: str and bytes both as BINSTRING (Latin-1 bytes), and
    Python 2 module names (fix_imports maps builtins/copyreg; scipy's private modules mapped here)."""

    dispatch = pickle._Pickler.dispatch.copy()

    def _binstring(self, data):
        if len(data) < 256:
            self.write(pickle.SHORT_BINSTRING + bytes([len(data)]) + data)
        else:
            self.write(pickle.BINSTRING + struct.pack("<i", len(data)) + data)

    def save_str(self, obj):
        self._binstring(obj.encode("latin-1"))
        self.memoize(obj)

    def save_bytes(self, obj):
        self._binstring(obj)
        self.memoize(obj)

    dispatch[str] = save_str
    dispatch[bytes] = save_bytes

    def save_global(self, obj, name=None):
        module = getattr(obj, "__module__", None)
        renamed = {"scipy.sparse._csc": "scipy.sparse.csc", "scipy.sparse._csr": "scipy.sparse.csr"}
        if module in renamed:
            self.write(pickle.GLOBAL + (renamed[module] + "\n" + obj.__name__ + "\n").encode("ascii"))
            self.memoize(obj)
            return
        super().save_global(obj, name)

    dispatch[type] = save_global


def py2_dumps(obj):
    buf = io.BytesIO()
    Py2Pickler(buf, protocol=2, fix_imports=True).dump(obj)
    return buf.getvalue()


def smpl_dict(body, chumpy, sparse_format):
    J = body["kintree_table"].shape[1]
    kintree = body["kintree_table"].astype(np.int64)
    kintree[0, 0] = 4294967295  # the root's parent as the official files store it
    regressor = body["J_regressor"].astype(np.float64)
    V = body["v_template"].shape[0]
    # The shipped body has no blend shapes: seeded ones in SMPL's shapes (10 betas, 9 × 23 pose terms).
    r = np.random.default_rng(3)
    shapedirs = body.get("shapedirs", 0.01 * r.standard_normal((V, 3, 10)))
    posedirs = body.get("posedirs", 0.001 * r.standard_normal((V, 3, 9 * (J - 1))))
    sparse = scipy.sparse.csc_matrix(regressor) if sparse_format == "csc" else scipy.sparse.csr_matrix(regressor)
    return {
        "v_template": body["v_template"].astype(np.float64),
        "f": body["f"].astype(np.uint32),
        "J_regressor": sparse,
        "weights": body["weights"].astype(np.float64),
        "kintree_table": kintree,
        "shapedirs": chumpy.Ch(shapedirs.astype(np.float64)),
        "posedirs": posedirs.astype(np.float64),
        "J": np.zeros((J, 3)),
        "bs_style": "lbs",
        "bs_type": "lrotmin",
        "vert_sym_idxs": np.arange(body["v_template"].shape[0], dtype=np.int64),
    }


def values_dict():
    r = np.random.default_rng(5)
    v = {
        "f4": r.standard_normal((3, 4)).astype(np.float32),
        "f8": r.standard_normal((2, 3, 2)),
        "i1": np.array([-128, -1, 0, 127], dtype=np.int8),
        "i2": np.array([-32768, -2, 3, 32767], dtype=np.int16),
        "i4": np.array([[-(2**31), 7], [2**31 - 1, 0]], dtype=np.int32),
        "i8": np.array([-(2**62), 2**62, -1], dtype=np.int64),
        "u1": np.array([0, 200, 255], dtype=np.uint8),
        "u2": np.array([0, 65535], dtype=np.uint16),
        "u4": np.array([0, 4294967295], dtype=np.uint32),
        "u8": np.array([0, 2**63 - 1], dtype=np.uint64),
        "b1": np.array([True, False, True]),
        "big_endian_f8": r.standard_normal((2, 3)).astype(">f8"),
        "big_endian_i4": np.array([1, -2, 300000], dtype=">i4"),
        "fortran": np.asfortranarray(r.standard_normal((3, 5))),
        "fortran_3d": np.asfortranarray(np.arange(24, dtype=np.float64).reshape(2, 3, 4)),
        "zero_d": np.array(2.5),
        "empty": np.zeros((0, 3)),
        "scalar_f8": np.float64(-1.25),
        "scalar_i8": np.int64(-7),
        "python_int": 42,
        "python_float": 0.1,
        "list_of_numbers": [1, 2.5, -3],
    }
    return v


def rotations(torch, n, sites, g):
    """(n, sites, 3, 3) rotation matrices (Rodrigues of random axis-angles), float32 as torch computes."""
    aa = 0.5 * torch.randn(n, sites, 3, generator=g, dtype=torch.float64)
    th = aa.norm(dim=-1, keepdim=True).unsqueeze(-1)
    k = aa / aa.norm(dim=-1, keepdim=True)
    kx = torch.zeros(n, sites, 3, 3, dtype=torch.float64)
    kx[..., 0, 1], kx[..., 0, 2], kx[..., 1, 2] = -k[..., 2], k[..., 1], -k[..., 0]
    kx = kx - kx.transpose(-1, -2)
    return (torch.eye(3, dtype=torch.float64) + th.sin() * kx + (1 - th.cos()) * kx @ kx).float()


def write_hostile_pt(torch, outdir):
    """torch.save-layout zips a hostile writer makes (found by a review): a storage count whose byte size
    wraps to 0, a stride wider than 64 bits, one broadcast tensor listed 40 times, a data.pkl that
    inflates to 80 MB. Each must end in an InputError, within the file's memory budget."""
    import collections, io, zipfile

    class Storage:
        def __init__(self, cls, key, count):
            self.cls, self.key, self.count = cls, key, count

    class Tensor:
        def __init__(self, st, offset, size, stride):
            self.args = (st, offset, tuple(size), tuple(stride), False, collections.OrderedDict())

        def __reduce__(self):
            return (torch._utils._rebuild_tensor_v2, self.args)

    class Pickler(pickle.Pickler):
        def persistent_id(self, obj):
            return ("storage", obj.cls, obj.key, "cpu", obj.count) if isinstance(obj, Storage) else None

    def write(name, obj, members, pkl=None, compression=zipfile.ZIP_STORED):
        b = io.BytesIO()
        Pickler(b, protocol=2).dump(obj)
        with zipfile.ZipFile(os.path.join(outdir, name), "w", compression) as z:
            z.writestr("archive/data.pkl", pkl if pkl is not None else b.getvalue())
            z.writestr("archive/byteorder", "little")
            for k, v in members.items():
                z.writestr("archive/data/" + k, v)

    write("pt_count_overflow.pt", [Tensor(Storage(torch.DoubleStorage, "0", 2**61), 0, (40, 72), (72, 1))], {"0": b""})
    f72 = np.zeros(72, dtype=np.float32).tobytes()
    write("pt_wide_stride.pt", [Tensor(Storage(torch.FloatStorage, "0", 72), 0, (40, 72), (2**64, 1))], {"0": f72})
    t = Tensor(Storage(torch.FloatStorage, "0", 72), 0, (200000, 72), (0, 1))
    write("pt_same_tensor.pt", [t] * 40, {"0": f72})
    write("pt_big_datapkl.pt", None, {}, pkl=b"\x80\x02]" + b"\x00" * (80 << 20), compression=zipfile.ZIP_DEFLATED)
    # Issue 28: a tensor of rank 500,000 over a 1-byte storage (spun for hours in the reader), and one of rank
    # 40 (a fuzz seed); stride-0 u8 tensors that widen a byte into 900,000 frames.
    one = Storage(torch.ByteStorage, "0", 1)
    write("pt_high_rank.pt", [Tensor(one, 0, (1,) * 500000, (0,) * 500000)], {"0": b"\x00"})
    write("pt_rank40.pt", [Tensor(one, 0, (1,) * 40, (0,) * 40)], {"0": b"\x00"})
    write("pt_stride0.pt", [Tensor(one, 0, (900000, 72), (0, 0))], {"0": b"\x00"})


def legacy_storage_blob(storage_pickle, keys=b"\x80\x02]X\x01\x00\x00\x000a.", data=b"", info=b"\x80\x02}."):
    """A legacy torch.save blob (what torch.storage._load_from_bytes reads), by hand: the pickles of the magic
    number, the protocol version 1001, the system info and the storage, the key list, then per key its
    element count (int64) and elements."""
    magic = b"\x80\x02\x8a\x0a" + (0x1950A86A20F9469CFC6C).to_bytes(10, "little") + b"."
    return magic + b"\x80\x02M\xe9\x03." + info + storage_pickle + keys + data


def empty_byte_storage_pickle():  # ('storage', torch.ByteStorage, '0', 'cpu', 0) as a persistent id
    return (b"\x80\x02(X\x07\x00\x00\x00storagectorch\nByteStorage\nX\x01\x00\x00\x000"
            b"X\x03\x00\x00\x00cpuK\x00tQ.")


def binbytes(b):
    return b"B" + len(b).to_bytes(4, "little") + b


def write_hostile_pickles(outdir):
    """Issue 28's plain pickles (no torch needed): storage blobs nested inside storage blobs (6,000 deep
    overflowed the stack; 40 deep is the fuzz seed), and one blob or one _codecs.encode call replayed from the
    memo (4,000 × 1 MiB reached 4 GB; 100 × 16 KiB is the seed). Each must end in one InputError."""
    load = b"ctorch.storage\n_load_from_bytes\n"

    def nested(depth):
        inner = empty_byte_storage_pickle()
        for _ in range(depth):
            inner = b"\x80\x02" + load + binbytes(legacy_storage_blob(inner, data=(0).to_bytes(8, "little"))) + b"\x85R."
        return inner

    for name, depth in (("nested_blobs.pkl", 6000), ("nested_blobs_seed.pkl", 40)):
        with open(os.path.join(outdir, name), "wb") as f:
            f.write(nested(depth))

    def replay(blob_bytes, times):
        # The blob's system info is a bytes value of blob_bytes: each call copies it, the storage is empty.
        info = b"\x80\x02" + binbytes(b"\x00" * blob_bytes) + b"."
        blob = legacy_storage_blob(empty_byte_storage_pickle(), data=(0).to_bytes(8, "little"), info=info)
        body = b"\x80\x02](" + load + b"q\x00" + binbytes(blob) + b"q\x01\x85R" + b"h\x00h\x01\x85R" * (times - 1)
        return body + b"e."

    def encode_replay(chars, times):
        text = b"X" + chars.to_bytes(4, "little") + b"a" * chars
        body = b"\x80\x02](c_codecs\nencode\nq\x00" + text + b"q\x01X\x06\x00\x00\x00latin1q\x02\x86R"
        return body + b"h\x00h\x01h\x02\x86R" * (times - 1) + b"e."

    for name, data in (("memo_replay.pkl", replay(1 << 20, 4000)), ("memo_replay_seed.pkl", replay(16 << 10, 100)),
                       ("memo_encode.pkl", encode_replay(1 << 20, 4000)),
                       ("memo_encode_seed.pkl", encode_replay(16 << 10, 100))):
        with open(os.path.join(outdir, name), "wb") as f:
            f.write(data)


def write_processed(torch, root, g):
    """The official preprocessing's outputs (torch.save of lists, one item per sequence):
    processed_imuposer/DIP_IMU/test (pose (N,72), recorded accs/oris of 6 sites, virtual vacc/vrot),
    processed_imuposer/AMASS/ACCAD (pose (N,24,3), vacc/vrot only), and a 25 fps dict
    processed_imuposer_25fps/dip_test.pt (pose (N,24,3,3)) whose second sequence holds NaN.
    Each sequence's arrays are also saved as .npy (ROOT/expect/SET.I.KEY.npy) for the checks."""
    exp = os.path.join(root, "expect")
    os.makedirs(exp, exist_ok=True)

    def save_set(folder, name, lists):
        os.makedirs(folder, exist_ok=True)
        for key, items in lists.items():
            torch.save(items, os.path.join(folder, key + ".pt"))
            for i, t in enumerate(items):
                np.save(os.path.join(exp, "%s.%d.%s.npy" % (name, i, key)), t.numpy())

    def seq(n, pose_shape):
        return {
            "pose": 0.2 * torch.randn(n, *pose_shape, generator=g),
            "tran": torch.randn(n, 3, generator=g),
            "shape": torch.ones(10),
            "joint": torch.randn(n, 24, 3, generator=g),
            "vacc": torch.randn(n, 6, 3, generator=g),
            "vrot": rotations(torch, n, 6, g),
            "accs": 5 * torch.randn(n, 6, 3, generator=g),
            "oris": rotations(torch, n, 6, g),
        }

    dip = [seq(n, (72,)) for n in (40, 33)]
    save_set(os.path.join(root, "processed_imuposer", "DIP_IMU", "test"), "DIP_IMU_test",
             {k: [s[k] for s in dip] for k in dip[0]})
    amass = [seq(n, (24, 3)) for n in (30,)]
    save_set(os.path.join(root, "processed_imuposer", "AMASS", "ACCAD"), "AMASS_ACCAD",
             {k: [s[k] for s in amass] for k in ("pose", "tran", "shape", "joint", "vacc", "vrot")})
    d25 = [seq(n, (24, 3, 3)) for n in (26, 12)]
    for s_ in d25:
        s_["pose"] = rotations(torch, s_["pose"].shape[0], 24, g)
    d25[1]["accs"][4, 2, 1] = float("nan")
    os.makedirs(os.path.join(root, "processed_imuposer_25fps"), exist_ok=True)
    torch.save({"joint": [s_["joint"] for s_ in d25], "pose": [s_["pose"] for s_ in d25],
                "shape": [s_["shape"] for s_ in d25], "tran": [s_["tran"] for s_ in d25],
                "acc": [s_["accs"] for s_ in d25], "ori": [s_["oris"] for s_ in d25]},
               os.path.join(root, "processed_imuposer_25fps", "dip_test.pt"))
    for i, s_ in enumerate(d25):
        for key in ("pose", "tran", "accs", "oris"):
            np.save(os.path.join(exp, "dip_test.%d.%s.npy" % (i, key)), s_[key].numpy())
    # Predictions saved from the official model with torch.save: (N, 24, 3, 3) rotations.
    torch.save(rotations(torch, 28, 24, g), os.path.join(os.path.dirname(root), "pred_rot.pt"))


def main():
    body_path, outdir = sys.argv[1], sys.argv[2]
    os.makedirs(outdir, exist_ok=True)
    chumpy = throwaway_chumpy(outdir)
    body = dict(np.load(body_path))

    with open(os.path.join(outdir, "smpl_py2.pkl"), "wb") as f:
        f.write(py2_dumps(smpl_dict(body, chumpy, "csc")))
    with open(os.path.join(outdir, "smpl_py3.pkl"), "wb") as f:
        pickle.dump(smpl_dict(body, chumpy, "csr"), f, protocol=4)
    d = smpl_dict(body, chumpy, "csc")
    np.save(os.path.join(outdir, "smpl.shapedirs.npy"), d["shapedirs"].x)
    np.save(os.path.join(outdir, "smpl.posedirs.npy"), d["posedirs"])

    values = values_dict()
    extra = {"nested": {"inner": [1, (2, 3)], "text": "ünïcode"}, "bytes": b"\x00\xff", "none": None}
    with open(os.path.join(outdir, "values.pkl"), "wb") as f:
        pickle.dump({**values, **extra}, f, protocol=5)
    with open(os.path.join(outdir, "values_py2.pkl"), "wb") as f:
        f.write(py2_dumps({**values, **extra}))
    with open(os.path.join(outdir, "values_p2.pkl"), "wb") as f:
        pickle.dump(values, f, protocol=2)  # Python 3 at protocol 2: bytes through _codecs.encode
    for k, x in values.items():
        a = np.asarray(x)
        if a.dtype.kind == "b" or a.dtype == np.uint8:
            a = a.astype(np.uint8)
        elif a.dtype.kind == "f":
            a = a.astype("<f4" if a.dtype.itemsize == 4 else "<f8")
        elif a.dtype.kind in "iu":
            a = a.astype(np.int64)
        np.save(os.path.join(outdir, "values." + k + ".npy"), np.array(a, order="C"))  # keeps 0-d as 0-d

    # DIP-IMU: 60 Hz, 17 sensors; NaN runs of 3 frames (filled) and, in sensor 8, of 20 (left).
    n = 80
    t = np.arange(n) / 60.0
    acc = np.stack([np.sin(t[:, None] * (1 + np.arange(17)[None, :])) for _ in range(3)], axis=-1)
    ori = np.tile(np.eye(3), (n, 17, 1, 1))
    ori[:, :, 0, 1] = 0.01 * t[:, None]
    gt = 0.01 * np.tile(np.arange(72, dtype=np.float64), (n, 1)) * np.cos(t)[:, None]
    acc[30:33, 7, :] = np.nan
    ori[50:53, 0, :, :] = np.nan
    with open(os.path.join(outdir, "dip_py2.pkl"), "wb") as f:
        f.write(py2_dumps({"imu_acc": acc, "imu_ori": ori, "gt": gt}))
    acc_gap = acc.copy()
    acc_gap[20:40, 8, :] = np.nan
    with open(os.path.join(outdir, "dip_gap.pkl"), "wb") as f:
        f.write(py2_dumps({"imu_acc": acc_gap, "imu_ori": ori, "gt": gt}))
    with open(os.path.join(outdir, "dip_missing_ori.pkl"), "wb") as f:
        f.write(py2_dumps({"imu_acc": acc, "gt": gt}))
    with open(os.path.join(outdir, "dip_16_sensors.pkl"), "wb") as f:
        f.write(py2_dumps({"imu_acc": acc[:, :16], "imu_ori": ori, "gt": gt}))
    np.save(os.path.join(outdir, "dip.acc.npy"), acc)
    np.save(os.path.join(outdir, "dip.ori.npy"), ori)
    np.save(os.path.join(outdir, "dip.gt.npy"), gt)

    # Hostile: a chumpy object holding itself; one empty 3000×3000 sparse matrix under 40 keys.
    cycle = chumpy.Ch(None)
    cycle.x = cycle
    with open(os.path.join(outdir, "chumpy_cycle.pkl"), "wb") as f:
        pickle.dump({"shapedirs": cycle}, f, protocol=2)
    big = scipy.sparse.csc_matrix((3000, 3000))
    with open(os.path.join(outdir, "sparse_keys.pkl"), "wb") as f:
        pickle.dump({"k%d" % i: big for i in range(40)}, f, protocol=4)
    # indptr [0, 5, 0] over no indices: rises past the indices before it falls (found by pickle_fuzz in CI).
    bad = scipy.sparse.csc_matrix((3, 2))
    bad.indptr = np.array([0, 5, 0], dtype=np.int32)
    with open(os.path.join(outdir, "sparse_indptr.pkl"), "wb") as f:
        pickle.dump({"J_regressor": bad}, f, protocol=4)
    # torch tensors in a plain pickle (the IMUPoser dataset's way): Debian's python3-torch, when present.
    try:
        import torch
    except ImportError:
        torch = None
    if torch is not None:
        g = torch.Generator().manual_seed(4)
        tensors = {
            "imu": torch.randn(10, 60, generator=g),
            "pose": torch.randn(10, 72, generator=g, dtype=torch.float64),
            "view": torch.arange(24).reshape(4, 6)[:, 1:4],  # strided, offset into its storage
            "transposed": torch.arange(6, dtype=torch.int32).reshape(2, 3).t(),
            "flags": torch.tensor([True, False, True]),
        }
        for protocol in (2, 4):
            with open(os.path.join(outdir, "tensors_p%d.pkl" % protocol), "wb") as f:
                pickle.dump(tensors, f, protocol=protocol)
        # torch.save itself: the zip layout (archive/data.pkl + archive/data/KEY), a dict, a list and a bare
        # tensor at the root; and the legacy layout (refused with a message).
        torch.save(tensors, os.path.join(outdir, "tensors.pt"))
        torch.save([tensors["imu"], tensors["view"]], os.path.join(outdir, "tensor_list.pt"))
        torch.save(tensors["pose"], os.path.join(outdir, "tensor.pt"))
        torch.save(tensors, os.path.join(outdir, "tensors_legacy.pt"), _use_new_zipfile_serialization=False)
        # The IMUPoser dataset: imu (N, 60) = 5 × acc then 5 × 3×3 orientation, pose (N, 72), trans, betas.
        n = 50
        acc5 = torch.randn(n, 5, 3, generator=g)
        ori5 = torch.eye(3).repeat(n, 5, 1, 1)
        ori5[:, :, 0, 1] = 0.001 * torch.arange(n).unsqueeze(1)
        imuposer = {
            "imu": torch.cat([acc5.reshape(n, 15), ori5.reshape(n, 45)], dim=1),
            "pose": 0.1 * torch.randn(n, 72, generator=g),
            "trans": torch.randn(n, 3, generator=g),
            "betas": torch.zeros(10),
        }
        with open(os.path.join(outdir, "imuposer_p1_walking.pkl"), "wb") as f:
            pickle.dump(imuposer, f)
        # Issue 28: implausible values that imported silently (or as NaN poses): each must be refused.
        for name, key, value in (("imuposer_huge_pose.pkl", "pose", 1e300 * torch.ones(n, 72, dtype=torch.float64)),
                                 ("imuposer_1e10_pose.pkl", "pose", 1e10 * torch.ones(n, 72)),
                                 ("imuposer_nan_betas.pkl", "betas", torch.full((10,), float("nan"))),
                                 ("imuposer_many_betas.pkl", "betas", torch.zeros(5000))):
            with open(os.path.join(outdir, name), "wb") as f:
                pickle.dump(dict(imuposer, **{key: value}), f)
        np.save(os.path.join(outdir, "pred_huge.npy"), np.full((40, 72), 1e300))
        write_processed(torch, os.path.join(outdir, "processed"), g)
        write_hostile_pt(torch, outdir)
        np.save(os.path.join(outdir, "imuposer.acc.npy"), acc5.numpy())
        np.save(os.path.join(outdir, "imuposer.ori.npy"), ori5.numpy())
        for k, t in tensors.items():
            a = t.numpy()
            a = a.astype(np.uint8) if a.dtype == np.bool_ else a
            np.save(os.path.join(outdir, "tensors." + k + ".npy"), np.array(a, order="C"))
    write_hostile_pickles(outdir)
    with open(os.path.join(outdir, "object_array.pkl"), "wb") as f:
        pickle.dump({"x": np.array([1, "a"], dtype=object)}, f, protocol=2)
    with open(os.path.join(outdir, "os_system.pkl"), "wb") as f:
        pickle.dump({"x": os.system}, f, protocol=2)


if __name__ == "__main__":
    main()
