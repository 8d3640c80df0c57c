"""Neural-network surrogates: the paper's MLP (one network) and a deep ensemble of them.

The paper's network is fully connected, hidden layers of different widths with tanh, softplus,
sigmoid, trained with RMSprop on MSE with early stopping on a validation split. The input
mapping (unit cube, log where the variable is log-scaled) is held as buffers, so it is saved
with the weights. An ensemble trains ``ensemble_size`` networks from seeds ``seed + 1000 k`` and
predicts their mean, with their spread as the std.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from torch import nn

from .base import Cube, SurrogateBase
from .settings import Settings

ACTIVATIONS = {"tanh": nn.Tanh, "softplus": nn.Softplus, "sigmoid": nn.Sigmoid, "relu": nn.ReLU, "silu": nn.SiLU}


class MLP(nn.Module):
    """x (n, d) in design units -> y (n, m) network targets."""

    def __init__(self, d_out: int, hidden: list[int], activations: list[str], cube: Cube):
        super().__init__()
        layers: list[nn.Module] = []
        width = len(cube.lower)
        for h, act in zip(hidden, activations, strict=True):
            layers += [nn.Linear(width, h), ACTIVATIONS[act]()]
            width = h
        layers.append(nn.Linear(width, d_out))
        self.net = nn.Sequential(*layers)
        a, b = cube.warped_bounds()
        self.register_buffer("lower", torch.as_tensor(a, dtype=torch.float64))
        self.register_buffer("upper", torch.as_tensor(b, dtype=torch.float64))
        self.register_buffer("log", torch.as_tensor(cube.log, dtype=torch.bool))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        if bool(self.log.any()):
            x = x.clone()
            x[:, self.log] = torch.log(x[:, self.log])
        u = (x - self.lower) / (self.upper - self.lower)
        return self.net(u)


def train_network(
    x: np.ndarray, t: np.ndarray, s: Settings, seed: int, cube: Cube, weights: np.ndarray | None = None
) -> tuple[MLP, dict]:
    """One network on designs x (n, d) and targets t (n, m): RMSprop, MSE (each sample's squared
    error times its weight (n,), e.g. the realisations behind its target, when given; a target not
    measured (NaN) left out of the loss), early stopping on a seeded validation split (none below 10
    samples: then on the training loss)."""
    torch.manual_seed(seed)
    gen = np.random.default_rng(seed)
    n = len(x)
    idx = gen.permutation(n)
    n_val = int(round(s.validation_fraction * n)) if n >= 10 else 0
    val, tr = idx[:n_val], idx[n_val:]
    X = torch.as_tensor(x, dtype=torch.float64)
    measured = np.isfinite(t)
    T = torch.as_tensor(np.where(measured, t, 0.0), dtype=torch.float64)
    net = MLP(t.shape[1], list(s.hidden), list(s.activations), cube).to(torch.float64)
    opt = torch.optim.RMSprop(net.parameters(), lr=s.learning_rate, alpha=s.rho)
    W = torch.ones(n, dtype=torch.float64) if weights is None else torch.as_tensor(weights, dtype=torch.float64)
    M = None if measured.all() else torch.as_tensor(measured, dtype=torch.float64)

    def loss_fn(pred, target, rows):
        w = W[rows]
        if M is None:
            return ((pred - target) ** 2 * w[:, None]).sum() / (w.sum() * target.shape[1])
        wm = w[:, None] * M[rows]  # each target's weight, 0 where not measured
        return ((pred - target) ** 2 * wm).sum() / wm.sum().clamp_min(1e-300)

    best, best_state, since = float("inf"), None, 0
    bs = s.batch_size or len(tr)
    epochs_run = 0
    for _ in range(s.epochs):
        epochs_run += 1
        perm = tr[gen.permutation(len(tr))] if bs < len(tr) else tr
        for start in range(0, len(perm), bs):
            b = perm[start : start + bs]
            opt.zero_grad()
            loss = loss_fn(net(X[b]), T[b], b)
            loss.backward()
            opt.step()
        with torch.no_grad():
            monitor = (loss_fn(net(X[val]), T[val], val) if n_val else loss_fn(net(X[tr]), T[tr], tr)).item()
        if monitor < best - 1e-12:
            best, since = monitor, 0
            best_state = {k: v.clone() for k, v in net.state_dict().items()}
        else:
            since += 1
            if since >= s.patience:
                break
    if best_state is not None:
        net.load_state_dict(best_state)
    return net, {"epochs": epochs_run, "best_monitor_loss": best, "validation_points": int(n_val)}


class NetworkSurrogate(SurrogateBase):
    """``paper_mlp`` (one network) or ``ensemble`` (``ensemble_size`` networks, std = their spread)."""

    def fit(self, X, Y, weights=None) -> NetworkSurrogate:
        """Fit on designs X (n, d) and outputs Y (n, m); ``weights`` (n,) > 0 weigh each sample's
        squared error (a target aggregated over more realisations is less noisy)."""
        t = self._targets(X, Y)
        weights = self._weights(weights, len(t))
        s = self.settings
        torch.set_num_threads(s.threads)
        k = s.ensemble_size if s.kind == "ensemble" else 1
        self.members_, self.train_info_ = [], []
        for m in range(k):
            net, info = train_network(np.asarray(X, dtype=float), t, s, s.seed + 1000 * m, self.cube, weights)
            self.members_.append(net.eval())
            self.train_info_.append(info)
        return self

    def predict(self, X):
        """Mean and (ensemble) std of the outputs, (n, m) each, in their units; std None for one network."""
        X = self._checked(X)
        with torch.no_grad():
            xt = torch.as_tensor(X, dtype=torch.float64)
            preds = self.outputs.inverse(np.stack([m(xt).numpy() for m in self.members_]))[0]
        return preds.mean(axis=0), (preds.std(axis=0) if len(preds) > 1 else None)

    def save(self, path, extra=None) -> Path:
        path = Path(path)
        torch.save({"meta": self.meta(extra), "members": [m.state_dict() for m in self.members_]}, path)
        return path

    @classmethod
    def read(cls, path: Path, names_in, cube: Cube) -> NetworkSurrogate:
        blob = torch.load(path, weights_only=True)
        obj = cls.restored(blob["meta"], path, names_in, cube)
        s = obj.settings
        obj.members_ = []
        for sd in blob["members"]:
            net = MLP(len(obj.names_out), list(s.hidden), list(s.activations), obj.cube).to(torch.float64)
            net.load_state_dict(sd)
            obj.members_.append(net.eval())
        return obj
