import numpy as np
import pytest

from sampling.designspace import DesignSpace, UnitCube
from surrogate.model import ModelMismatchError, Settings, create
from surrogate.model import load as load_surrogate
from surrogate.transforms import OutputChain

# results pass through trained networks: CI runs these again under other SIMD kernels (.ci/run)
pytestmark = pytest.mark.numerics

NAMES = [
    "derailment_coefficient",
    "vertical_force_kN",
    "wheel_load_reduction",
    "wheelset_lateral_force_kN",
    "overturning_coefficient",
]
LO, HI = np.zeros(9), np.ones(9) * 2.0
CUBE = DesignSpace.box(LO, HI).cube


def smooth(X):
    u = X / 2.0
    base = 0.3 + 0.2 * np.sin(2 * u[:, 0]) + 0.1 * u[:, 1] * u[:, 2] + 0.05 * u[:, 3:].sum(axis=1)
    return np.stack([base, 80 + 20 * base, base * 0.8, 30 + 10 * u[:, 4], 0.2 + 0.3 * u[:, 5] ** 2], axis=1)


def data(n, seed=0):
    X = np.random.default_rng(seed).uniform(LO, HI, (n, 9))
    return X, smooth(X)


# the paper's output transforms (the pipeline's config maps them onto these settings by name)
PAPER = {
    "output_caps": {"derailment_coefficient": 1.5},
    "output_scales": {"vertical_force_kN": 200.0, "wheelset_lateral_force_kN": 150.0},
}


def fit(kind="paper_mlp", n=300, **kw):
    X, Y = data(n)
    s = Settings(kind=kind, hidden=[32, 24, 16], epochs=kw.pop("epochs", 1500), seed=3, **{**PAPER, **kw})
    return create(s, [f"v{i}" for i in range(9)], NAMES, CUBE).fit(X, Y)


@pytest.mark.parametrize("standardise, tolerance", [(False, 0.10), (True, 0.03)])
def test_fits_a_smooth_function_of_nine_variables(standardise, tolerance):
    """300 samples of a smooth 9-variable function: the paper's fixed output scales reach
    < 10 % mean relative error per metric (H/150 kN leaves its target almost constant, so
    MSE hardly sees it); z-scored targets reach < 3 %."""
    m = fit(standardise_outputs=standardise)
    Xt, Yt = data(200, seed=1)
    pred, std = m.predict(Xt)
    rel = np.abs(pred - Yt) / np.abs(Yt)
    assert rel.mean(axis=0).max() < tolerance
    assert std is None


def test_scaling_round_trips_and_caps_qp():
    X, Y = data(20)
    cube = UnitCube(LO, HI)
    np.testing.assert_allclose(cube.from_unit(cube.to_unit(X)), X)
    scales = {"vertical_force_kN": 200.0, "wheelset_lateral_force_kN": 150.0}
    Y[0, 0] = 4.0
    chain = OutputChain.fitted(NAMES, Y, caps={NAMES[0]: 1.5}, scales=scales)
    t = chain.forward(Y)
    assert t[0, 0] == 1.5 and t[1, 1] == pytest.approx(Y[1, 1] / 200)
    back, _ = chain.inverse(t)
    np.testing.assert_allclose(back[1:], Y[1:])
    with pytest.raises(ValueError, match="output_scales.*'P'.*not outputs"):
        OutputChain.fitted(NAMES, Y, scales={"P": 2.0})


def test_every_output_chain_inverts_its_forward_and_carries_the_spread():
    """Cap aside (not invertible), forward then inverse is the identity for every step and their
    chain; the inverse's spread is the first-order one: d(e^u) = e^u du, scales multiply."""
    X, Y = data(30)
    Y = Y.copy()
    chain = OutputChain.fitted(
        NAMES, Y, scales={"vertical_force_kN": 200.0}, log=[NAMES[0], NAMES[4]], standardise=True
    )
    t = chain.forward(Y)
    np.testing.assert_allclose(t.mean(axis=0), 0.0, atol=1e-12)
    back, _ = chain.inverse(t)
    np.testing.assert_allclose(back, Y, rtol=1e-12)
    eps = 1e-7 * np.ones_like(t)
    lo, hi = chain.inverse(t - eps)[0], chain.inverse(t + eps)[0]
    _, spread = chain.inverse(t, eps)
    np.testing.assert_allclose(spread, (hi - lo) / 2, rtol=1e-5)
    again = OutputChain.from_list(chain.to_list())
    np.testing.assert_array_equal(again.forward(Y), t)


def test_a_log_scaled_input_is_modelled_in_log_space():
    """The unit cube of a log-scaled variable is uniform in log x (the sampler's mapping): the
    geometric mean of the bounds maps to 1/2; the network sees that coordinate."""
    cube = UnitCube(np.array([1.0, 0.0]), np.array([100.0, 1.0]), np.array([True, False]))
    u = cube.to_unit(np.array([[10.0, 0.25]]))
    np.testing.assert_allclose(u, [[0.5, 0.25]])
    np.testing.assert_allclose(cube.from_unit(u), [[10.0, 0.25]])
    with pytest.raises(ValueError, match="positive lower bound"):
        UnitCube(np.array([0.0]), np.array([1.0]), np.array([True]))
    # the surrogate models in the design space's own cube, the one the sampler draws in
    from optimise.problem import nearest_distance
    from sampling.designspace import Variable

    space = DesignSpace((Variable("k", "N/m", 1e5, 1e7, 1e6, log=True), Variable("c", "N*s/m", 1e3, 5e3, 2e3)))
    x = space.from_unit(np.random.default_rng(1).uniform(0, 1, (50, 2)))
    model = create(Settings(kind="gp", output_scales={}), space.names, ["y"], space.cube)
    np.testing.assert_array_equal(model.cube.to_unit(x), space.to_unit(x))
    np.testing.assert_allclose(model.cube.from_unit(space.to_unit(x)), x, rtol=1e-13)
    # the optimiser's distances are the same unit cube's: one decade of k is half the cube's side
    assert nearest_distance(np.array([[1e5, 1e3]]), np.array([[1e6, 1e3]]), space)[0] == pytest.approx(0.5)
    # y = log10(x): linear in the network's input when x is log-scaled, so a small linear-ish fit suffices
    rng = np.random.default_rng(0)
    x = np.exp(rng.uniform(0, np.log(100.0), (60, 1)))
    s = Settings(kind="gp", seed=0)
    log_model = create(s, ["x"], ["y"], UnitCube(np.array([1.0]), np.array([100.0]), np.array([True]))).fit(
        x, np.log10(x)
    )
    lin_model = create(s, ["x"], ["y"], UnitCube(np.array([1.0]), np.array([100.0]), np.array([False]))).fit(
        x, np.log10(x)
    )
    assert log_model.gps_[0].kernel_.k1.k2.length_scale > lin_model.gps_[0].kernel_.k1.k2.length_scale
    xt = np.array([[1.5], [3.0], [50.0]])
    assert np.abs(log_model.predict(xt)[0] - np.log10(xt)).max() < 1e-3


def test_training_is_deterministic():
    a, b = fit(n=60, epochs=200), fit(n=60, epochs=200)
    X, _ = data(10, seed=4)
    np.testing.assert_array_equal(a.predict(X)[0], b.predict(X)[0])


def test_a_fit_and_its_folds_on_a_process_pool_are_the_ones_made_here():
    """The fit on all the data and the k folds' fits are independent seeded jobs: run together on a
    process pool they give, bit for bit, the surrogate and the CV quality made one after another in
    this process (where the loop's training runs does not change the study)."""
    from functools import partial

    from sampling.executors import LocalPool, gather
    from surrogate.quality import cross_validate, validated_fit

    X, Y = data(60)
    s = Settings(kind="ensemble", ensemble_size=2, hidden=[16, 12, 8], epochs=150, seed=3, **PAPER)
    make = partial(create, s, [f"v{i}" for i in range(9)], NAMES, CUBE)
    model, quality = validated_fit(make, X, Y, folds=3, seed=1)
    pool = LocalPool(workers=2, timeout_s=120.0)
    try:
        pooled, pooled_quality = validated_fit(make, X, Y, folds=3, seed=1, run=partial(gather, pool))
    finally:
        pool.close()
    Xt, _ = data(10, seed=4)
    np.testing.assert_array_equal(pooled.predict(Xt)[0], model.predict(Xt)[0])
    np.testing.assert_array_equal(pooled.predict(Xt)[1], model.predict(Xt)[1])
    assert pooled_quality == quality
    assert cross_validate(make, X, Y, folds=3, seed=1) == quality  # the same folds as the CV alone
    assert quality["folds"] == 3 and all(np.isfinite(v) for v in quality["r2"].values())


def test_save_load_and_refuse_a_model_for_another_design_space(tmp_path):
    m = fit(n=40, epochs=100)
    p = m.save(tmp_path / "m.pt")
    X, _ = data(5, seed=2)
    again = load_surrogate(p, names_in=m.names_in, cube=CUBE)
    np.testing.assert_array_equal(again.predict(X)[0], m.predict(X)[0])
    with pytest.raises(ModelMismatchError, match="trained for variables"):
        load_surrogate(p, names_in=m.names_in, cube=DesignSpace.box(LO, HI * 2).cube)


def test_ensemble_std_grows_away_from_the_data():
    rng = np.random.default_rng(0)
    X = rng.uniform(LO, HI / 2, (150, 9))  # data only in the lower half of every variable
    s = Settings(
        kind="ensemble", hidden=[24, 16], activations=["tanh", "softplus"], epochs=600, ensemble_size=5, seed=1, **PAPER
    )
    m = create(s, [f"v{i}" for i in range(9)], NAMES, CUBE).fit(X, smooth(X))
    _, std_in = m.predict(rng.uniform(LO, HI / 2, (100, 9)))
    _, std_out = m.predict(rng.uniform(HI * 0.8, HI, (100, 9)))
    assert (std_out / np.abs(smooth(rng.uniform(HI * 0.8, HI, (100, 9))))).mean() > 2 * (
        std_in / np.abs(smooth(rng.uniform(LO, HI / 2, (100, 9))))
    ).mean()


def test_a_large_batch_predicts_as_its_rows_do():
    """100 000 designs in one call: finite, and each row as predicted on its own (batching is not
    part of the model)."""
    m = fit(n=40, epochs=10)
    X, _ = data(100_000, seed=9)
    mean, _ = m.predict(X)
    assert mean.shape == (100_000, 5) and np.all(np.isfinite(mean))
    some = [0, 12_345, 99_999]
    alone = np.vstack([m.predict(X[i : i + 1])[0] for i in some])
    np.testing.assert_allclose(alone, mean[some], rtol=1e-5, atol=1e-9)


@pytest.mark.parametrize("kind", ["paper_mlp", "gp"])
def test_log_transformed_qp_predicts_positive_qp(kind):
    X, Y = data(80)
    s = Settings(
        kind=kind,
        hidden=[24, 16],
        activations=["tanh", "softplus"],
        epochs=600,
        seed=1,
        log_outputs=["derailment_coefficient"],
        standardise_outputs=True,
        **PAPER,
    )
    m = create(s, [f"v{i}" for i in range(9)], NAMES, CUBE).fit(X, Y)
    Xt, Yt = data(50, seed=5)
    pred, _ = m.predict(Xt)
    assert np.all(pred[:, 0] > 0)
    assert np.mean(np.abs(pred[:, 0] - Yt[:, 0]) / Yt[:, 0]) < 0.1


def test_gp_hyperparameters_from_a_subset_still_condition_on_every_sample():
    """With gp_hyper_max the kernel is fitted on a seeded subset, but the GP is conditioned on all
    samples: it interpolates the noise-free samples outside the subset too (a GP fitted on the
    subset alone would not), and generalises about as well as one fitted on everything."""
    X, Y = data(120)
    Xt, Yt = data(200, seed=9)
    full = fit("gp", n=120, output_scales={}, standardise_outputs=True)
    sub = fit("gp", n=120, output_scales={}, standardise_outputs=True, gp_hyper_max=40)
    outside = np.setdiff1d(np.arange(120), np.random.default_rng(3).choice(120, 40, replace=False))  # model seed 3
    span = np.ptp(Y, axis=0)
    err = np.abs(sub.predict(X)[0] - Y) / span
    assert err[outside].max() < 1e-4  # noise-free samples are interpolated, inside the subset or not
    e_full = np.abs(full.predict(Xt)[0] - Yt).mean(axis=0) / span
    e_sub = np.abs(sub.predict(Xt)[0] - Yt).mean(axis=0) / span
    assert np.all(e_sub < 0.05) and np.all(e_sub < 3 * e_full + 1e-3)
    for a, b in zip(sub.gps_, full.gps_, strict=True):  # conditioned on all 120 samples
        assert a.X_train_.shape == b.X_train_.shape == (120, 9)


def test_a_gp_whose_kernel_matrix_is_singular_gets_jitter_instead_of_crashing():
    """Length scales at their bound (no input matters) and noise 1e-10: sklearn's Cholesky fails;
    the fit escalates the diagonal jitter and conditions anyway."""
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import ConstantKernel, Matern, WhiteKernel

    from surrogate.model import GP_ALPHA_LADDER, condition_gp

    rng = np.random.default_rng(0)
    u = rng.uniform(0, 1, (400, 9))
    y = np.sin(3 * u[:, 0])
    kernel = ConstantKernel(1e5) * Matern(length_scale=[1e5] * 9, nu=2.5) + WhiteKernel(1e-10)
    with pytest.raises(np.linalg.LinAlgError):
        GaussianProcessRegressor(kernel=kernel, normalize_y=True, optimizer=None).fit(u, y)
    gp = condition_gp(kernel, u, y, seed=0, optimise=False)
    assert gp.alpha > GP_ALPHA_LADDER[0]
    assert np.all(np.isfinite(gp.predict(u[:20], return_std=True)))


@pytest.mark.parametrize("kind", ["gp", "paper_mlp"])
def test_an_output_measured_on_too_few_samples_is_refused_naming_it(kind):
    """A NaN target is an output not measured on that sample (a raced case): one is left out of the
    fit, an output measured on fewer than two samples cannot be fitted and is refused by name."""
    from surrogate.model import Settings, SurrogateFitError, create

    X = np.random.default_rng(1).uniform(0, 1, (30, 3))
    Y = np.column_stack([X[:, 0], X[:, 0] ** 2])

    def model():
        s = Settings(kind=kind, output_scales={}, epochs=50, hidden=[8], activations=["tanh"])
        return create(s, ["a", "b", "c"], ["m0", "m1"], DesignSpace.box(np.zeros(3), np.ones(3)).cube)

    one = Y.copy()
    one[4, 1] = np.nan
    assert np.all(np.isfinite(model().fit(X, one).predict(X[:5])[0]))
    few = Y.copy()
    few[1:, 1] = np.nan
    with pytest.raises(SurrogateFitError, match=r"output 'm1': measured \(finite\) on 1 of 30 samples"):
        model().fit(X, few)


def test_a_gp_on_an_objective_that_ignores_most_inputs_fits_on_a_subset_and_all_samples():
    from surrogate.model import Settings, create

    rng = np.random.default_rng(2)
    X = rng.uniform(0, 1, (300, 9))
    Y = np.column_stack([X[:, 0] + 1.0, 2.0 * X[:, 0] ** 2 + 1.0, np.exp(X[:, 1])])
    st = Settings(kind="gp", gp_hyper_max=40, output_scales={}, seed=3)
    model = create(st, [f"x{i}" for i in range(9)], ["a", "b", "c"], DesignSpace.box(np.zeros(9), np.ones(9)).cube).fit(
        X, Y
    )
    Xt = rng.uniform(0, 1, (50, 9))
    mean, std = model.predict(Xt)
    truth = np.column_stack([Xt[:, 0] + 1.0, 2.0 * Xt[:, 0] ** 2 + 1.0, np.exp(Xt[:, 1])])
    assert np.all(np.isfinite(std)) and np.abs(mean - truth).max() < 1e-2


def test_weights_let_the_many_realisation_targets_decide():
    """A sample's weight multiplies its squared error: half the designs carry targets off by +20 %
    (a noisy one-realisation estimate) at weight 0.05; the fit follows the rest (weight 1), and with
    equal weights it is pulled towards the offset ones."""
    X, Y = data(200, seed=5)
    noisy = np.arange(len(X)) % 2 == 0
    Yb = np.where(noisy[:, None], Y * 1.2, Y)
    s = Settings(kind="paper_mlp", hidden=[32, 24, 16], epochs=800, seed=3, standardise_outputs=True, **PAPER)
    w = np.where(noisy, 0.05, 1.0)
    weighted = create(s, [f"v{i}" for i in range(9)], NAMES, CUBE).fit(X, Yb, weights=w)
    equal = create(s, [f"v{i}" for i in range(9)], NAMES, CUBE).fit(X, Yb)
    Xt, Yt = data(300, seed=6)
    err_w = np.abs(weighted.predict(Xt)[0] / Yt - 1).mean()
    err_e = np.abs(equal.predict(Xt)[0] / Yt - 1).mean()
    assert err_w < 0.04 < err_e  # equal weights land near +10 %
    with pytest.raises(ValueError, match="weights must be 200 finite positive"):
        create(s, [f"v{i}" for i in range(9)], NAMES, CUBE).fit(X, Yb, weights=np.zeros(200))
