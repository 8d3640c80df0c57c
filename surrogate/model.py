"""Surrogate estimator: paper MLP, deep ensemble, or Gaussian process, one contract.

``Surrogate(settings, names_in, names_out, lower, upper)`` only stores; ``fit(X, Y)`` returns
self; ``predict(X)`` -> (mean (n, m), std (n, m) or None) in the metrics' own units.
X: (n, d) designs in design units; Y: (n, m) metrics in their units.
"""

from __future__ import annotations

import hashlib
import json
import platform
from dataclasses import asdict
from pathlib import Path

import numpy as np
import torch
from torch import nn

from .mlp import MLP
from .scaling import scale_outputs, unscale_outputs
from .settings import Settings


class ModelMismatchError(ValueError):
    """A stored surrogate was trained for another design space or metric set."""


class SurrogateFitError(RuntimeError):
    """A surrogate could not be fitted to the data (the message says which output and why)."""


# diagonal jitter tried in turn when a GP's kernel matrix is not positive definite (in the units of
# the normalised outputs, whose variance is 1): sklearn's default first, then larger
GP_ALPHA_LADDER = (1e-10, 1e-8, 1e-6, 1e-4, 1e-2)


def condition_gp(kernel, u: np.ndarray, y: np.ndarray, *, seed: int, optimise: bool, restarts: int = 2):
    """A GaussianProcessRegressor on (u (n, d), y (n,)), its kernel fitted (``optimise``) or fixed,
    with the smallest jitter of :data:`GP_ALPHA_LADDER` that makes the kernel matrix positive
    definite. Raises :class:`SurrogateFitError` when none does."""
    from sklearn.gaussian_process import GaussianProcessRegressor

    errors = []
    for alpha in GP_ALPHA_LADDER:
        gp = GaussianProcessRegressor(
            kernel=kernel,
            alpha=alpha,
            normalize_y=True,
            random_state=seed,
            n_restarts_optimizer=restarts if optimise else 0,
            optimizer="fmin_l_bfgs_b" if optimise else None,
        )
        try:
            return gp.fit(u, y)
        except (np.linalg.LinAlgError, ValueError) as exc:  # sklearn: "not returning a positive definite matrix"
            errors.append(f"alpha {alpha:g}: {str(exc).splitlines()[0][:160]}")
    raise SurrogateFitError(
        f"Gaussian process on {len(u)} samples: the kernel matrix stays singular with every jitter tried ("
        + "; ".join(errors)
        + ")"
    )


def _train_member(x: np.ndarray, t: np.ndarray, s: Settings, seed: int, lower, upper) -> tuple[MLP, dict]:
    torch.manual_seed(seed)
    gen = np.random.default_rng(seed)
    n = len(x)
    idx = gen.permutation(n)
    n_val = int(round(s.validation_fraction * n)) if n >= 10 else 0
    val, tr = idx[:n_val], idx[n_val:]
    X = torch.as_tensor(x, dtype=torch.float64)
    T = torch.as_tensor(t, dtype=torch.float64)
    net = MLP(
        x.shape[1], t.shape[1], list(s.hidden), list(s.activations), torch.as_tensor(lower), torch.as_tensor(upper)
    ).to(torch.float64)
    opt = torch.optim.RMSprop(net.parameters(), lr=s.learning_rate, alpha=s.rho)
    loss_fn = nn.MSELoss()
    best, best_state, since = float("inf"), None, 0
    bs = s.batch_size or len(tr)
    epochs_run = 0
    for _ in range(s.epochs):
        epochs_run += 1
        perm = tr[gen.permutation(len(tr))] if bs < len(tr) else tr
        for start in range(0, len(perm), bs):
            b = perm[start : start + bs]
            opt.zero_grad()
            loss = loss_fn(net(X[b]), T[b])
            loss.backward()
            opt.step()
        with torch.no_grad():
            monitor = loss_fn(net(X[val]), T[val]).item() if n_val else loss_fn(net(X[tr]), T[tr]).item()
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


class Surrogate:
    def __init__(
        self, settings: Settings, names_in: list[str], names_out: list[str], lower: np.ndarray, upper: np.ndarray
    ):
        self.settings = settings
        self.names_in = list(names_in)
        self.names_out = list(names_out)
        self.lower = np.asarray(lower, dtype=float)
        self.upper = np.asarray(upper, dtype=float)

    # --- fitting
    def fit(self, X: np.ndarray, Y: np.ndarray) -> Surrogate:
        X, Y = np.asarray(X, dtype=float), np.asarray(Y, dtype=float)
        self._check_x(X)
        if Y.ndim != 2 or Y.shape != (len(X), len(self.names_out)):
            raise ValueError(f"Y must be (n, {len(self.names_out)}), got {Y.shape}")
        s = self.settings
        torch.set_num_threads(s.threads)
        t = scale_outputs(Y, self.names_out, s.output_scales, s.qp_cap)
        self._qp = (
            self.names_out.index("derailment_coefficient") if "derailment_coefficient" in self.names_out else None
        )
        if s.log_qp and self._qp is not None:
            t[:, self._qp] = np.log(np.maximum(t[:, self._qp], 1e-6))
        if s.standardise_outputs:
            self.t_mean_, self.t_std_ = t.mean(axis=0), np.maximum(t.std(axis=0), 1e-12)
        else:
            self.t_mean_, self.t_std_ = np.zeros(t.shape[1]), np.ones(t.shape[1])
        t = (t - self.t_mean_) / self.t_std_
        self.train_info_ = []
        if s.kind == "gp":
            self.gps_ = self._fit_gp(X, t)
            self.members_ = []
        else:
            k = s.ensemble_size if s.kind == "ensemble" else 1
            self.members_ = []
            for m in range(k):
                net, info = _train_member(X, t, s, s.seed + 1000 * m, self.lower, self.upper)
                self.members_.append(net.eval())
                self.train_info_.append(info)
        self.n_train_ = len(X)
        return self

    def _fit_gp(self, X, t):
        import warnings

        from sklearn.exceptions import ConvergenceWarning
        from sklearn.gaussian_process.kernels import ConstantKernel, Matern, WhiteKernel

        u = (X - self.lower) / (self.upper - self.lower)
        m = self.settings.gp_hyper_max
        sub = np.arange(len(u))
        if m is not None and len(u) > m:  # the likelihood's O(n^3) per step bounded; the GP then sees every sample
            sub = np.sort(np.random.default_rng(self.settings.seed).choice(len(u), m, replace=False))
        gps = []
        with warnings.catch_warnings():
            # a length scale at its upper bound means the metric does not depend on that variable: expected
            warnings.simplefilter("ignore", ConvergenceWarning)
            for j in range(t.shape[1]):
                kernel = ConstantKernel(1.0) * Matern(length_scale=np.ones(X.shape[1]), nu=2.5) + WhiteKernel(
                    1e-4, noise_level_bounds=(1e-10, 1e-1)
                )
                try:
                    gp = condition_gp(kernel, u[sub], t[sub, j], seed=self.settings.seed, optimise=True)
                    if len(sub) < len(u):
                        gp = condition_gp(gp.kernel_, u, t[:, j], seed=self.settings.seed, optimise=False)
                except SurrogateFitError as exc:
                    raise SurrogateFitError(f"output {self.names_out[j]!r}: {exc}") from None
                gps.append(gp)
        return gps

    # --- prediction
    def _check_x(self, X: np.ndarray) -> None:
        if X.ndim != 2 or X.shape[1] != len(self.names_in):
            raise ValueError(f"X must be (n, {len(self.names_in)}) in the order {self.names_in}, got {X.shape}")

    def predict(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """Mean and (ensemble/GP) std of the metrics, (n, m) each, in the metrics' units."""
        if not hasattr(self, "n_train_"):
            raise RuntimeError("surrogate is not fitted: call fit() or load() first")
        X = np.asarray(X, dtype=float)
        self._check_x(X)
        names, scales = self.names_out, self.settings.output_scales
        if self.settings.kind == "gp":
            u = (X - self.lower) / (self.upper - self.lower)
            res = [gp.predict(u, return_std=True) for gp in self.gps_]
            mean = np.stack([r[0] for r in res], axis=1) * self.t_std_ + self.t_mean_
            std = np.stack([r[1] for r in res], axis=1) * self.t_std_
            if self.settings.log_qp and "derailment_coefficient" in names:
                j = names.index("derailment_coefficient")
                mean[:, j] = np.exp(mean[:, j])
                std[:, j] = mean[:, j] * std[:, j]  # first-order: d(exp u) = exp(u) du
            return unscale_outputs(mean, names, scales), unscale_outputs(std, names, scales)
        with torch.no_grad():
            xt = torch.as_tensor(X, dtype=torch.float64)
            preds = np.stack([m(xt).numpy() for m in self.members_]) * self.t_std_ + self.t_mean_
        if self.settings.log_qp and "derailment_coefficient" in names:
            j = names.index("derailment_coefficient")
            preds[..., j] = np.exp(preds[..., j])
        mean = unscale_outputs(preds.mean(axis=0), names, scales)
        std = unscale_outputs(preds.std(axis=0), names, scales) if len(preds) > 1 else None
        return mean, std

    # --- persistence
    def fingerprint(self) -> str:
        payload = {
            "in": self.names_in,
            "out": self.names_out,
            "lower": self.lower.tolist(),
            "upper": self.upper.tolist(),
        }
        return hashlib.sha256(json.dumps(payload).encode()).hexdigest()[:16]

    def save(self, path: str | Path, extra: dict | None = None) -> Path:
        if self.settings.kind == "gp":
            import pickle

            path = Path(path).with_suffix(".gp.pkl")
            path.write_bytes(pickle.dumps({"meta": self._meta(extra), "gps": self.gps_}))
            return path
        path = Path(path)
        torch.save({"meta": self._meta(extra), "members": [m.state_dict() for m in self.members_]}, path)
        return path

    def _meta(self, extra):
        return {
            "settings": asdict(self.settings),
            "names_in": self.names_in,
            "names_out": self.names_out,
            "lower": self.lower.tolist(),
            "upper": self.upper.tolist(),
            "n_train": self.n_train_,
            "fingerprint": self.fingerprint(),
            "t_mean": self.t_mean_.tolist(),
            "t_std": self.t_std_.tolist(),
            "torch": str(torch.__version__),
            "numpy": np.__version__,
            "python": platform.python_version(),
            "train_info": getattr(self, "train_info_", []),
            **(extra or {}),
        }

    @classmethod
    def load(cls, path: str | Path, *, names_in: list[str], lower: np.ndarray, upper: np.ndarray) -> Surrogate:
        """Load a saved surrogate; refuse one trained for another design space."""
        path = Path(path)
        if path.name.endswith(".gp.pkl"):
            import pickle

            blob = pickle.loads(path.read_bytes())
        else:
            blob = torch.load(path, weights_only=True)
        meta = blob["meta"]
        if (
            meta["names_in"] != list(names_in)
            or not np.allclose(meta["lower"], lower)
            or not np.allclose(meta["upper"], upper)
        ):
            raise ModelMismatchError(
                f"{path}: surrogate was trained for variables {meta['names_in']} with bounds "
                f"{meta['lower']}..{meta['upper']}, not for {list(names_in)} {list(lower)}..{list(upper)}"
            )
        obj = cls(
            Settings(**meta["settings"]),
            meta["names_in"],
            meta["names_out"],
            np.array(meta["lower"]),
            np.array(meta["upper"]),
        )
        obj.n_train_ = meta["n_train"]
        obj.meta_ = meta
        obj.t_mean_, obj.t_std_ = np.array(meta["t_mean"]), np.array(meta["t_std"])
        if "gps" in blob:
            obj.gps_ = blob["gps"]
            obj.members_ = []
            return obj
        s = obj.settings
        obj.members_ = []
        for sd in blob["members"]:
            net = MLP(
                len(obj.names_in),
                len(obj.names_out),
                list(s.hidden),
                list(s.activations),
                torch.as_tensor(obj.lower),
                torch.as_tensor(obj.upper),
            ).to(torch.float64)
            net.load_state_dict(sd)
            obj.members_.append(net.eval())
        return obj
