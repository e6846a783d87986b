import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rskills.learning import SE, SEARD, CrKR, GaussianProcess

RNG = np.random.default_rng(2)
D, G = 3, 4
S = RNG.uniform(-1, 1, (60, D))
GAMMA = np.column_stack([np.sin(2 * S[:, 0]), S[:, 1] * S[:, 2], np.cos(S.sum(axis=1)), S[:, 0] ** 2])
COSTS = RNG.uniform(0.01, 1.0, 60)
TEST = RNG.uniform(-1.2, 1.2, (9, D))
SHARED = SEARD(1.0, [0.6, 0.8, 1.1])
PER_OUTPUT = [SEARD(1.0 + 0.5 * g, [0.5 + 0.1 * g, 0.9, 1.2 - 0.1 * g]) for g in range(G)]
LAM = 0.05


def refit(kernels, S, Gamma, costs, **kwargs):
    return CrKR(kernels, lam=LAM, **kwargs).fit(S, Gamma, costs)


def assert_same_model(a, b, atol=1e-8):
    mean_a, var_a = a.predict(TEST, return_var=True)
    mean_b, var_b = b.predict(TEST, return_var=True)
    np.testing.assert_allclose(mean_a, mean_b, atol=atol)
    np.testing.assert_allclose(var_a, var_b, atol=atol)


def dense_crkr(kernel, S, Gamma, costs, lam, Xs, jitter=1e-10):
    """Algorithm 1 with an explicit inverse."""
    inv = np.linalg.inv(kernel(S, S) + lam * np.diag(costs) + jitter * np.eye(len(S)))
    Ks = kernel(S, Xs)
    return Ks.T @ inv @ Gamma, kernel.diag(Xs) - np.einsum("ij,ik,kj->j", Ks, inv, Ks)


@pytest.mark.parametrize("kernels", [SHARED, PER_OUTPUT], ids=["shared", "per-output"])
def test_matches_algorithm_1_dense(kernels):
    model = refit(kernels, S, GAMMA, COSTS)
    mean, var = model.predict(TEST, return_var=True)
    assert mean.shape == var.shape == (9, G)
    for g in range(G):
        kernel = kernels if isinstance(kernels, SEARD) else kernels[g]
        ref_mean, ref_var = dense_crkr(kernel, S, GAMMA[:, g], COSTS, LAM, TEST)
        np.testing.assert_allclose(mean[:, g], ref_mean, atol=1e-8)
        np.testing.assert_allclose(var[:, g], ref_var, atol=1e-8)
    single_mean, single_var = model.predict(TEST[0], return_var=True)
    assert single_mean.shape == (G,)
    np.testing.assert_allclose(single_mean, mean[0])
    np.testing.assert_allclose(single_var, var[0])


def test_zero_costs_reduce_to_gp_with_noise_equal_to_the_jitter():
    jitter = 1e-4
    model = CrKR(SHARED, lam=LAM, jitter=jitter).fit(S, GAMMA, np.zeros(60))
    gp = GaussianProcess(SHARED, noise_variance=jitter, jitter=0.0).fit(S, GAMMA)
    mean, var = model.predict(TEST, return_var=True)
    gp_mean, gp_var = gp.predict(TEST, return_var=True)
    np.testing.assert_allclose(mean, gp_mean, atol=1e-8)
    np.testing.assert_allclose(var, np.repeat(gp_var[:, None], G, axis=1), atol=1e-8)
    # and equal costs c act as GP noise λc
    model = CrKR(SHARED, lam=LAM, jitter=0.0).fit(S, GAMMA, np.full(60, 0.3))
    gp = GaussianProcess(SHARED, noise_variance=LAM * 0.3, jitter=0.0).fit(S, GAMMA)
    np.testing.assert_allclose(model.predict(TEST), gp.predict(TEST), atol=1e-10)


def test_variance_at_a_training_state_shrinks_with_its_cost():
    variances = []
    for cost in (10.0, 1.0, 0.1, 0.01, 0.0):
        costs = COSTS.copy()
        costs[7] = cost
        variances.append(refit(SHARED, S, GAMMA, costs).predict(S[7], return_var=True)[1][0])
    assert all(a > b for a, b in zip(variances, variances[1:]))
    assert variances[-1] < 1e-6


def test_a_failed_sample_pulls_the_mean_less_and_leaves_more_variance():
    """Learning from every trial with its cost (Kober et al.'s CrKR): a success at s = 0 played γ = 0; at s = 0.3 a
    trial played γ = 1. Given as a failure (cost 1), it pulls the mean at 0.3 toward 1 less than as a success (cost
    0.001), and the variance there stays wider, so exploration keeps searching around it."""
    kernel = SE(1.0, 0.5)
    states, outputs = np.array([[0.0], [0.3]]), np.array([[0.0], [1.0]])
    means, variances = {}, {}
    for label, cost in (("success", 0.001), ("failure", 1.0)):
        model = CrKR(kernel, lam=1.0).fit(states, outputs, [0.001, cost])
        mean, var = model.predict(states[1], return_var=True)
        means[label], variances[label] = mean[0], var[0]
    without = CrKR(kernel, lam=1.0).fit(states[:1], outputs[:1], [0.001]).predict(states[1])[0]
    assert without < means["failure"] < means["success"] < 1.0
    assert means["success"] - without > 2 * (means["failure"] - without)
    assert variances["failure"] > 2 * variances["success"]


def test_kober_variance_is_thesis_plus_lambda():
    thesis = refit(PER_OUTPUT, S, GAMMA, COSTS)
    kober = refit(PER_OUTPUT, S, GAMMA, COSTS, variance="kober")
    np.testing.assert_allclose(kober.predict(TEST, return_var=True)[1] - thesis.predict(TEST, return_var=True)[1],
                               LAM, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(kober.predict(TEST), thesis.predict(TEST))


@pytest.mark.parametrize("kernels", [SHARED, PER_OUTPUT], ids=["shared", "per-output"])
def test_adds_equal_a_refit(kernels):
    from_empty = CrKR(kernels, lam=LAM)
    from_fit = CrKR(kernels, lam=LAM).fit(S[:5], GAMMA[:5], COSTS[:5])
    for i in range(60):  # crosses the initial capacity (16) twice
        from_empty.add(S[i], GAMMA[i], COSTS[i])
        if i >= 5:
            from_fit.add(S[i], GAMMA[i], COSTS[i])
    full = refit(kernels, S, GAMMA, COSTS)
    assert_same_model(from_empty, full)  # measured ~1e-14
    assert_same_model(from_fit, full)
    np.testing.assert_array_equal(from_empty.states, S)
    np.testing.assert_array_equal(from_empty.outputs, GAMMA)
    np.testing.assert_array_equal(from_empty.costs, COSTS)


@pytest.mark.parametrize("kernels", [SHARED, PER_OUTPUT], ids=["shared", "per-output"])
def test_retune_equals_a_fresh_fit_with_the_new_kernels_and_lambda(kernels):
    shorter = ([SEARD(k.variance, k.lengthscales / 2) for k in kernels] if isinstance(kernels, list)
               else SEARD(kernels.variance, kernels.lengthscales / 2))
    model = refit(kernels, S[:40], GAMMA[:40], COSTS[:40])
    model.retune(shorter, lam=0.3)
    model.add(S[40], GAMMA[40], COSTS[40])  # and it keeps growing from the new factors
    fresh = CrKR(shorter, lam=0.3).fit(S[:41], GAMMA[:41], COSTS[:41])
    assert_same_model(model, fresh)
    assert not np.allclose(model.predict(TEST), refit(kernels, S[:41], GAMMA[:41], COSTS[:41]).predict(TEST))
    with pytest.raises(ValueError, match="lam"):
        model.retune(lam=0.0)
    with pytest.raises(ValueError, match="Kernel"):
        model.retune([SHARED] * (len(model.kernels) + 1))
    wider = SEARD(1.0, np.ones(S.shape[1] + 1))
    with pytest.raises(ValueError, match="input dimensions"):
        model.retune([wider] * len(model.kernels))


@pytest.mark.parametrize("kernels", [SHARED, PER_OUTPUT], ids=["shared", "per-output"])
def test_remove_equals_a_refit_without_the_sample(kernels):
    model = refit(kernels, S, GAMMA, COSTS)
    keep = list(range(60))
    for index in (0, 58, 17, -1, 30):
        model.remove(index)
        del keep[index]
        assert_same_model(model, refit(kernels, S[keep], GAMMA[keep], COSTS[keep]))
    np.testing.assert_array_equal(model.states, S[keep])  # insertion order kept
    model.add(S[0], GAMMA[0], COSTS[0])
    keep.append(0)
    assert_same_model(model, refit(kernels, S[keep], GAMMA[keep], COSTS[keep]))


def test_remove_every_sample_gives_the_prior_back():
    model = refit(SHARED, S[:3], GAMMA[:3], COSTS[:3])
    for _ in range(3):
        model.remove(0)
    mean, var = model.predict(TEST, return_var=True)
    assert model.n_samples == 0 and not mean.any()
    np.testing.assert_allclose(var, 1.0)
    with pytest.raises(IndexError, match="out of range"):
        model.remove(0)
    empty = CrKR(SHARED, lam=LAM).fit(np.empty((0, D)), np.empty((0, G)), [])
    assert empty.n_samples == 0 and empty.n_outputs == G
    for i in range(3):
        empty.add(S[i], GAMMA[i], COSTS[i])
    assert_same_model(empty, refit(SHARED, S[:3], GAMMA[:3], COSTS[:3]))


@settings(max_examples=20, deadline=None)
@given(st.lists(st.tuples(st.booleans(), st.integers(0, 1000)), min_size=1, max_size=40))
def test_any_sequence_of_adds_and_removes_equals_a_refit(operations):
    model, kept, next_sample = CrKR(SHARED, lam=LAM), [], 0
    for is_add, number in operations:
        if is_add or not kept:
            model.add(S[next_sample % 60], GAMMA[next_sample % 60], COSTS[next_sample % 60])
            kept.append(next_sample % 60)
            next_sample += 1
        else:
            index = number % len(kept)
            model.remove(index)
            del kept[index]
    if kept:
        assert_same_model(model, refit(SHARED, S[kept], GAMMA[kept], COSTS[kept]))
    else:
        assert model.n_samples == 0


def test_no_samples_gives_the_prior():
    for model in (CrKR(PER_OUTPUT), CrKR(SHARED, n_outputs=G), CrKR(SHARED, bounds=np.tile([-1.0, 1.0], (G, 1)))):
        mean, var = model.predict(TEST, return_var=True)
        assert mean.shape == (9, G) and not mean.any()
        expected = SHARED.diag(TEST)[:, None] if model.shared else np.array([k.variance for k in PER_OUTPUT])
        np.testing.assert_allclose(var, np.broadcast_to(expected, (9, G)))
    _, var = CrKR(SHARED, lam=0.3, variance="kober", n_outputs=2).predict(TEST, return_var=True)
    np.testing.assert_allclose(var, 1.3)
    with pytest.raises(ValueError, match="number of outputs"):
        CrKR(SHARED).predict(TEST)


def test_sample_respects_bounds_and_is_reproducible():
    bounds = np.array([[-0.2, 0.2], [-np.inf, np.inf], [0.0, 0.05], [2.0, 3.0]])  # output 3's mean is below
    model = CrKR(SHARED, lam=1.0, bounds=bounds).fit(S[:10], GAMMA[:10], COSTS[:10])
    states = np.repeat(TEST[:1], 2000, axis=0)
    draws = model.sample(states, np.random.default_rng(4))
    assert draws.shape == (2000, G)
    assert np.all(draws >= bounds[:, 0]) and np.all(draws <= bounds[:, 1])
    np.testing.assert_array_equal(draws, model.sample(states, np.random.default_rng(4)))
    one = model.sample(TEST[0], np.random.default_rng(4))
    assert one.shape == (G,)
    # the untruncated output follows N(mean, var)
    mean, var = model.predict(TEST[0], return_var=True)
    assert draws[:, 1].mean() == pytest.approx(mean[1], abs=4 * np.sqrt(var[1] / 2000))
    assert draws[:, 1].var() == pytest.approx(var[1], rel=0.15)
    free = CrKR(SHARED, lam=1.0).fit(S[:10], GAMMA[:10], COSTS[:10]).sample(states, np.random.default_rng(4))
    np.testing.assert_allclose(free.mean(axis=0), mean, atol=4 * np.sqrt(var.max() / 2000))
    with pytest.raises(ValueError, match="Generator"):
        model.sample(TEST[0], 4)


def test_sample_without_variance_is_the_clipped_mean():
    model = CrKR(SHARED, lam=LAM, bounds=np.tile([-0.1, 0.1], (G, 1))).fit(S, GAMMA, np.zeros(60))
    draw = model.sample(S[3], np.random.default_rng(0))
    np.testing.assert_allclose(draw, np.clip(model.predict(S[3]), -0.1, 0.1), atol=1e-3)


def test_duplicate_states_do_not_crash():
    states = np.vstack([S[:10], S[:10]])
    model = CrKR(SHARED, lam=LAM).fit(states, np.vstack([GAMMA[:10], GAMMA[:10]]), np.zeros(20))
    model.add(S[0], GAMMA[0], 0.0)
    model.add(S[0], GAMMA[0] + 0.1, 0.0)
    mean, var = model.predict(TEST, return_var=True)
    assert np.isfinite(mean).all() and np.isfinite(var).all() and (var >= 0).all()
    model.remove(0)
    assert np.isfinite(model.predict(TEST)).all()


def test_data_views_are_read_only():
    model = refit(SHARED, S[:5], GAMMA[:5], COSTS[:5])
    assert model.n_samples == 5 and model.states.shape == (5, D) and model.outputs.shape == (5, G)
    with pytest.raises(ValueError, match="read-only"):
        model.states[0, 0] = 1.0


def test_bad_input_names_the_sample():
    bad = S[:10].copy()
    bad[6, 2] = np.nan
    with pytest.raises(ValueError, match="states S is not finite at sample 6"):
        CrKR(SHARED).fit(bad, GAMMA[:10], COSTS[:10])
    bad = GAMMA[:10].copy()
    bad[2, 0] = np.inf
    with pytest.raises(ValueError, match="outputs Gamma is not finite at sample 2"):
        CrKR(SHARED).fit(S[:10], bad, COSTS[:10])
    with pytest.raises(ValueError, match="costs is not finite at sample 4"):
        CrKR(SHARED).fit(S[:10], GAMMA[:10], np.where(np.arange(10) == 4, np.nan, 0.1))
    with pytest.raises(ValueError, match="sample 8 has cost -0.5"):
        CrKR(SHARED).fit(S[:10], GAMMA[:10], np.where(np.arange(10) == 8, -0.5, 0.1))
    with pytest.raises(ValueError, match="9 samples, expected 10"):
        CrKR(SHARED).fit(S[:10], GAMMA[:9], COSTS[:10])
    with pytest.raises(ValueError, match="4 columns"):
        CrKR(PER_OUTPUT).fit(S[:10], GAMMA[:10, :3], COSTS[:10])
    with pytest.raises(ValueError, match="3 columns"):
        CrKR(SHARED).fit(S[:10, :2], GAMMA[:10], COSTS[:10])
    model = refit(SHARED, S[:10], GAMMA[:10], COSTS[:10])
    with pytest.raises(ValueError, match="index 10"):
        model.add(S[10], GAMMA[10], -1.0)
    with pytest.raises(ValueError, match="state s must be finite"):
        model.add([0.0, np.nan, 0.0], GAMMA[10], 0.1)
    with pytest.raises(ValueError, match="4 columns"):
        model.add(S[10], GAMMA[10, :2], 0.1)
    with pytest.raises(ValueError, match="states S is not finite at sample 1"):
        model.predict(np.vstack([S[0], [np.inf, 0.0, 0.0]]))
    assert model.n_samples == 10  # nothing half-added


def test_bad_constructor_arguments():
    with pytest.raises(ValueError, match="variance must be one of"):
        CrKR(SHARED, variance="gp")
    for lam in (-1.0, 0.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="lam must be finite and > 0"):
            CrKR(SHARED, lam=lam)
    with pytest.raises(ValueError, match="output 1"):
        CrKR(SHARED, bounds=[[0.0, 1.0], [1.0, 0.0]])
    with pytest.raises(ValueError, match="inconsistent numbers of outputs"):
        CrKR(PER_OUTPUT, bounds=np.tile([0.0, 1.0], (3, 1)))
    with pytest.raises(ValueError, match="input dimensions"):
        CrKR([SEARD(1.0, [1.0]), SEARD(1.0, [1.0, 1.0])])
    with pytest.raises(TypeError, match=r"kernels\[1\]"):
        CrKR([SE(1.0, 1.0), "SE"])


def test_return_std_is_the_square_root_of_return_var_for_the_gp_crkr_and_sparse_crkr():
    from rskills.learning import GaussianProcess, SparseCrKR

    rng = np.random.default_rng(4)
    S, costs = rng.uniform(-1, 1, (12, 3)), rng.uniform(0.1, 1.0, 12)
    Gamma = np.column_stack([np.sin(3 * S[:, 0]), S[:, 1]])
    models = [CrKR(SHARED, lam=0.5).fit(S, Gamma, costs),
              SparseCrKR(CrKR(SHARED, lam=0.5), 6, "anms").fit(S, Gamma, costs),
              GaussianProcess(SHARED, noise_variance=0.1).fit(S, Gamma)]
    queries = rng.uniform(-1, 1, (5, 3))
    for model in models:
        mean_v, var = model.predict(queries, return_var=True)
        mean_s, std = model.predict(queries, return_std=True)
        np.testing.assert_array_equal(mean_s, mean_v)
        np.testing.assert_array_equal(std, np.sqrt(var))
        assert np.all(std > 0)
        with pytest.raises(ValueError, match="not both"):
            model.predict(queries, return_std=True, return_var=True)
