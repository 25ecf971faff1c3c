# Another method's predictions, written the way a user of the official PyTorch code writes them (issue 29):
# the official network (tests/model/export_official_model.py: its structure and parameter names, random
# weights, exported with torch.jit.trace) run by PyTorch itself on recorded IMUs, each sequence × combination
# saved with torch.save as (N, 24, 3, 3) rotation matrices in DIR/pred/SEQ/COMBO.pt; and TransPose's shape and
# rate: a 60 Hz motion's own poses as (N, 216) matrices in DIR/pred60/SEQ/lw.pt and 6imu.pt.
#   python3 official_predictions.py DIR   → DIR/official.pt, DIR/motions, DIR/imu, DIR/pred, DIR/motions60, DIR/pred60
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "model"))
from export_official_model import RNN, Export, axis_angle_to_matrices, sixd_to_matrices  # noqa: E402

COMBOS = {"lw": [0], "rp_h": [3, 4], "lw_rp_h": [0, 3, 4]}  # locations lw rw lp rp h → 0 … 4
ACC_SCALE = 30.0  # a TorchScript module's (the official code divides accelerations by 30)


def motion(path, frames, fps, rng):
    """An AMASS-schema motion: small random joint rotations, smoothed over time, and a walk forward."""
    raw = rng.normal(0, 0.25, (frames + 8, 72))
    poses = np.stack([raw[i:i + 9].mean(0) for i in range(frames)])
    trans = np.stack([np.zeros(frames), np.full(frames, 0.9), np.arange(frames) / fps], axis=1)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    np.savez(path, poses=poses, trans=trans, betas=np.zeros(10), mocap_framerate=np.array(float(fps)))
    return poses


def main(out):
    torch.manual_seed(11)
    net = Export(RNN(n_input=60, n_output=144, n_hidden=32)).eval()
    torch.jit.trace(net, torch.zeros(1, 125, 60)).save(f"{out}/official.pt")
    rng = np.random.default_rng(5)
    for k, frames in enumerate((70, 95)):
        seq = f"P1/clip{k}"
        motion(f"{out}/motions/{seq}.npz", frames, 25, rng)
        acc = rng.normal(0, 8, (frames, 5, 3))
        ori = axis_angle_to_matrices(rng.normal(0, 1.0, (frames, 5, 3)))
        os.makedirs(os.path.dirname(f"{out}/imu/{seq}.npz"), exist_ok=True)
        np.savez(f"{out}/imu/{seq}.npz", acc=acc, ori=ori.reshape(frames, 5, 9), fps=np.array(25.0))
        for name, locations in COMBOS.items():
            x = np.zeros((frames, 60), dtype=np.float32)
            for l in locations:  # the official input: acc / 30 of each present site, then its 3 × 3 orientation
                x[:, 3 * l:3 * l + 3] = (acc[:, l] / ACC_SCALE).astype(np.float32)
                x[:, 15 + 9 * l:15 + 9 * l + 9] = ori[:, l].reshape(frames, 9).astype(np.float32)
            with torch.no_grad():
                y = net(torch.from_numpy(x)[None])[0].double().numpy()
            os.makedirs(f"{out}/pred/{seq}", exist_ok=True)
            torch.save(torch.from_numpy(sixd_to_matrices(y)), f"{out}/pred/{seq}/{name}.pt")
    # 60 Hz: the motion's own poses, as TransPose writes its output (N, 24 · 3 · 3).
    poses = motion(f"{out}/motions60/P2/walk.npz", 150, 60, rng)
    mats = axis_angle_to_matrices(poses.reshape(150, 24, 3)).reshape(150, 216)
    os.makedirs(f"{out}/pred60/P2/walk", exist_ok=True)
    for label in ("lw", "6imu"):
        torch.save(torch.from_numpy(mats), f"{out}/pred60/P2/walk/{label}.pt")


if __name__ == "__main__":
    main(sys.argv[1])
