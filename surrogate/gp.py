"""Gaussian-process surrogate: one GP per output (scikit-learn), Matérn 5/2 with a length scale
per input on the unit cube (ARD, bounded below by ``gp_length_scale_min``), plus a white-noise
term; std from the GP's posterior."""

from __future__ import annotations

import pickle
import warnings
from pathlib import Path

import numpy as np

from .base import Cube, SurrogateBase, SurrogateFitError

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


class GPSurrogate(SurrogateBase):
    """One GP per output, on the samples that output was measured on (finite); with ``gp_hyper_max``
    the kernel is fitted on a seeded subset of at most that many samples (the likelihood's O(n³) per
    step bounded), then conditioned on every sample."""

    def fit(self, X, Y, weights=None) -> GPSurrogate:
        if weights is not None and np.ptp(self._weights(weights, len(X))) > 0:
            raise SurrogateFitError(
                "the Gaussian process takes no per-sample weights (targets on unequal realisations): use "
                "surrogate.kind paper_mlp or ensemble"
            )
        from sklearn.exceptions import ConvergenceWarning
        from sklearn.gaussian_process.kernels import ConstantKernel, Matern, WhiteKernel

        t = self._targets(X, Y)
        u = self.cube.to_unit(X)
        m = self.settings.gp_hyper_max
        sub = np.arange(len(u))
        if m is not None and len(u) > m:
            sub = np.sort(np.random.default_rng(self.settings.seed).choice(len(u), m, replace=False))
        self.gps_ = []
        with warnings.catch_warnings():
            # a length scale at its upper bound means the output does not depend on that variable: expected
            warnings.simplefilter("ignore", ConvergenceWarning)
            for j in range(t.shape[1]):
                matern = Matern(
                    length_scale=np.ones(u.shape[1]),
                    length_scale_bounds=(self.settings.gp_length_scale_min, 1e5),  # sklearn's upper bound
                    nu=2.5,
                )
                kernel = ConstantKernel(1.0) * matern + WhiteKernel(1e-4, noise_level_bounds=(1e-10, 1e-1))
                have = np.isfinite(t[:, j])  # the samples this output was measured on
                fit_rows = sub[have[sub]]
                try:
                    gp = condition_gp(kernel, u[fit_rows], t[fit_rows, j], seed=self.settings.seed, optimise=True)
                    if len(fit_rows) < have.sum():
                        gp = condition_gp(gp.kernel_, u[have], t[have, j], seed=self.settings.seed, optimise=False)
                except SurrogateFitError as exc:
                    raise SurrogateFitError(f"output {self.names_out[j]!r}: {exc}") from None
                self.gps_.append(gp)
        return self

    def predict(self, X):
        """Posterior mean and std of the outputs, (n, m) each, in their units."""
        u = self.cube.to_unit(self._checked(X))
        res = [gp.predict(u, return_std=True) for gp in self.gps_]
        return self.outputs.inverse(np.stack([r[0] for r in res], axis=1), np.stack([r[1] for r in res], axis=1))

    def save(self, path, extra=None) -> Path:
        path = Path(path).with_suffix(".gp.pkl")
        path.write_bytes(pickle.dumps({"meta": self.meta(extra), "gps": self.gps_}))
        return path

    @classmethod
    def read(cls, path: Path, names_in, cube: Cube) -> GPSurrogate:
        blob = pickle.loads(path.read_bytes())
        obj = cls.restored(blob["meta"], path, names_in, cube)
        obj.gps_ = blob["gps"]
        return obj
