# Exports a network the way docs/pose-model.md tells a user of the official PyTorch code to
# (torch.jit.trace of the `Export` wrapper), then checks imuposer's predictions with that module
# against PyTorch's own output. The network class has the official RNN's structure and parameter
# names, re-created from the paper here (the official code is not a dependency); weights are random.
#   export: python3 export_official_model.py export DIR  → DIR/official.pt, DIR/imu.npz, DIR/expected.npy
#   check:  python3 export_official_model.py check DIR PRED.npz  (exit 1 when they differ)
import sys

import numpy as np
import torch


class RNN(torch.nn.Module):
    def __init__(self, n_input, n_output, n_hidden, n_rnn_layer=2, bidirectional=True, dropout=0.2):
        super().__init__()
        self.rnn = torch.nn.LSTM(n_hidden, n_hidden, n_rnn_layer, bidirectional=bidirectional, batch_first=True)
        self.linear1 = torch.nn.Linear(n_input, n_hidden)
        self.linear2 = torch.nn.Linear(n_hidden * (2 if bidirectional else 1), n_output)
        self.dropout = torch.nn.Dropout(dropout)

    def forward(self, x):
        x = torch.relu(self.linear1(self.dropout(x)))
        return self.linear2(self.rnn(x)[0])


# --- the lines of docs/pose-model.md, unchanged ---
class Export(torch.nn.Module):
    def __init__(self, net):
        super().__init__()
        self.net = net
    def forward(self, x):              # x: (batch, frames, 60), the input layout above
        y = self.net(x)
        return y[0] if isinstance(y, tuple) else y   # (batch, frames, 144)
# ---


def sixd_to_matrices(y):
    """(frames, 144) → (frames, 24, 3, 3): columns a, b of each joint, Gram–Schmidt."""
    y = y.reshape(-1, 24, 6)
    a, b = y[..., 0:3], y[..., 3:6]
    c0 = a / np.linalg.norm(a, axis=-1, keepdims=True)
    c1 = b - (c0 * b).sum(-1, keepdims=True) * c0
    c1 /= np.linalg.norm(c1, axis=-1, keepdims=True)
    return np.stack([c0, c1, np.cross(c0, c1)], axis=-1)


def axis_angle_to_matrices(r):
    """(..., 3) axis-angle → (..., 3, 3) (Rodrigues)."""
    angle = np.linalg.norm(r, axis=-1, keepdims=True)
    k = r / np.maximum(angle, 1e-12)
    K = np.zeros(r.shape[:-1] + (3, 3))
    K[..., 0, 1], K[..., 0, 2], K[..., 1, 2] = -k[..., 2], k[..., 1], -k[..., 0]
    K[..., 1, 0], K[..., 2, 0], K[..., 2, 1] = k[..., 2], -k[..., 1], k[..., 0]
    s, c = np.sin(angle)[..., None], np.cos(angle)[..., None]
    return np.eye(3) + s * K + (1 - c) * (K @ K)


def export(out):
    torch.manual_seed(7)
    net = RNN(n_input=60, n_output=144, n_hidden=32)
    torch.jit.trace(Export(net).eval(), torch.zeros(1, 125, 60)).save(f"{out}/official.pt")
    frames = 40
    rng = np.random.default_rng(3)
    x = rng.normal(0, 0.5, (frames, 60)).astype(np.float32)
    # Orientations must be rotations (imuposer refuses others): random ones, the network sees them as given.
    x[:, 15:] = axis_angle_to_matrices(rng.normal(0, 1.0, (frames, 5, 3))).reshape(frames, 45).astype(np.float32)
    np.savez(f"{out}/imu.npz", acc=(x[:, :15] * 30).reshape(frames, 5, 3), ori=x[:, 15:].reshape(frames, 5, 9))
    with torch.no_grad():
        y = Export(net).eval()(torch.from_numpy(x)[None])[0].numpy()
    np.save(f"{out}/expected.npy", sixd_to_matrices(y))


def check(out, pred):
    expected = np.load(f"{out}/expected.npy")
    got = axis_angle_to_matrices(np.load(pred)["poses"].reshape(-1, 24, 3))
    worst = np.abs(got - expected).max()
    print(f"largest difference of the rotation matrices: {worst:.2e}")
    sys.exit(0 if worst < 1e-4 else 1)


if __name__ == "__main__":
    export(sys.argv[2]) if sys.argv[1] == "export" else check(sys.argv[2], sys.argv[3])
