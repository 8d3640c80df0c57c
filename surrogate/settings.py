"""The surrogate's settings (no torch here: the config schema takes its defaults from them)."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Settings:
    kind: str = "paper_mlp"  # paper_mlp | ensemble | gp
    hidden: list[int] = field(default_factory=lambda: [64, 48, 32])
    activations: list[str] = field(default_factory=lambda: ["tanh", "softplus", "sigmoid"])
    learning_rate: float = 0.01
    rho: float = 0.9
    epochs: int = 3000
    batch_size: int = 0
    validation_fraction: float = 0.2
    patience: int = 300
    ensemble_size: int = 5
    qp_cap: float = 1.5
    output_scales: dict[str, float] = field(
        default_factory=lambda: {"vertical_force_kN": 200.0, "wheelset_lateral_force_kN": 150.0}
    )
    cv_folds: int = 5
    seed: int = 1
    threads: int = 1
    standardise_outputs: bool = False  # False = the paper's fixed output scales only
    log_qp: bool = False  # fit log(Q/P) instead of Q/P (after the cap)
    gp_hyper_max: int | None = None  # gp: kernel hyperparameters fitted on at most this many samples (None: all)
