import numpy as np
import pytest
from scipy.linalg import LinAlgError

from rskills.learning import SE, SEARD, GaussianProcess
from rskills.learning._validation import jittered_cholesky
from rskills.learning.gp import fit_lengthscales

RNG = np.random.default_rng(1)
X = RNG.uniform(-2, 2, (30, 2))
Y = np.column_stack([np.sin(X[:, 0]) * np.cos(X[:, 1]), X[:, 0] ** 2 / 4]) + 0.05 * RNG.standard_normal((30, 2))
XS = RNG.uniform(-2.5, 2.5, (11, 2))
KERNEL = SEARD(1.2, [0.8, 1.3])
NOISE, JITTER = 0.02, 1e-10


def dense(kernel, X, y, Xs, noise):
    """eq. 3 and eq. 6 (log form) with an explicit inverse and slogdet."""
    Ky = kernel(X, X) + (noise + JITTER) * np.eye(len(X))
    inv = np.linalg.inv(Ky)
    Ks = kernel(X, Xs)
    mean = Ks.T @ inv @ y
    var = kernel.diag(Xs) - np.einsum("ij,ik,kj->j", Ks, inv, Ks)
    y2 = y.reshape(len(X), -1)
    lml = sum(-0.5 * col @ inv @ col - 0.5 * np.linalg.slogdet(Ky)[1] - 0.5 * len(X) * np.log(2 * np.pi)
              for col in y2.T)
    return mean, var, lml


@pytest.mark.parametrize("columns", [0, slice(None)], ids=["single output", "two outputs"])
def test_mean_variance_and_lml_match_dense(columns):
    y = Y[:, columns]
    gp = GaussianProcess(KERNEL, noise_variance=NOISE, jitter=JITTER)
    assert gp.fit(X, y) is gp
    mean, var = gp.predict(XS, return_var=True)
    ref_mean, ref_var, ref_lml = dense(KERNEL, X, y, XS, NOISE)
    assert mean.shape == ref_mean.shape and var.shape == (11,)
    np.testing.assert_allclose(mean, ref_mean, atol=1e-8)  # measured ~1e-14
    np.testing.assert_allclose(var, ref_var, atol=1e-8)
    assert gp.log_marginal_likelihood() == pytest.approx(ref_lml, abs=1e-8)
    assert gp.log_marginal_likelihood_value_ == pytest.approx(ref_lml, abs=1e-8)
    np.testing.assert_allclose(gp.predict(XS), mean)


@pytest.mark.parametrize("kernel", [SE(0.9, 0.7), KERNEL], ids=["SE", "SEARD"])
def test_lml_gradient_matches_central_differences(kernel):
    gp = GaussianProcess(kernel, noise_variance=NOISE, jitter=JITTER).fit(X, Y)
    theta = gp.theta + np.array([0.1, -0.2, 0.15, 0.3][: gp.theta.size])
    lml, grad = gp.log_marginal_likelihood(theta, return_gradient=True)
    assert lml == pytest.approx(gp.log_marginal_likelihood(theta), abs=1e-10)
    step = 1e-5
    numeric = []
    for j in range(theta.size):
        up, down = theta.copy(), theta.copy()
        up[j] += step
        down[j] -= step
        numeric.append((gp.log_marginal_likelihood(up) - gp.log_marginal_likelihood(down)) / (2 * step))
    np.testing.assert_allclose(grad, numeric, rtol=1e-6, atol=1e-6)  # measured ~1e-8 relative


def test_optimisation_increases_lml_and_recovers_lengthscale():
    rng = np.random.default_rng(7)
    x = rng.uniform(0, 5, (150, 1))
    true = SE(1.0, 0.5)
    f = np.linalg.cholesky(true(x, x) + 1e-8 * np.eye(150)) @ rng.standard_normal(150)
    y = f + 0.1 * rng.standard_normal(150)
    start = SE(0.3, 2.0)
    fixed = GaussianProcess(start, noise_variance=0.5).fit(x, y)
    tuned = GaussianProcess(start, noise_variance=0.5, optimize=True, n_restarts=2, rng=3).fit(x, y)
    assert tuned.log_marginal_likelihood_value_ > fixed.log_marginal_likelihood_value_ + 10
    assert 0.3 < tuned.kernel_.lengthscale < 0.8
    assert 0.003 < tuned.noise_variance_ < 0.03
    assert tuned.kernel is start  # the constructor's kernel is kept; the fitted one is kernel_


def test_optimisation_is_reproducible_with_a_seed():
    fits = [GaussianProcess(SE(1.0, 1.0), optimize=True, n_restarts=2, rng=np.random.default_rng(5)).fit(X, Y)
            for _ in range(2)]
    np.testing.assert_array_equal(fits[0].theta, fits[1].theta)


def test_no_samples_gives_the_prior():
    gp = GaussianProcess(KERNEL)
    mean, var = gp.predict(XS, return_var=True)
    np.testing.assert_array_equal(mean, np.zeros(11))
    np.testing.assert_allclose(var, KERNEL.diag(XS))
    mean, var = gp.fit(np.empty((0, 2)), np.empty((0, 3))).predict(XS, return_var=True)
    assert mean.shape == (11, 3) and not mean.any()
    np.testing.assert_allclose(var, 1.2)


def test_duplicate_inputs_are_fine():
    x = np.vstack([X, X[:5]])
    y = np.concatenate([Y[:, 0], Y[:5, 0]])
    mean, var = GaussianProcess(KERNEL, noise_variance=1e-9).fit(x, y).predict(XS, return_var=True)
    assert np.isfinite(mean).all() and np.isfinite(var).all()


def test_bad_input_is_named():
    bad = X.copy()
    bad[3, 1] = np.inf
    with pytest.raises(ValueError, match="sample 3"):
        GaussianProcess(KERNEL).fit(bad, Y)
    with pytest.raises(ValueError, match="sample 12"):
        GaussianProcess(KERNEL).fit(X, np.where(np.arange(30) == 12, np.nan, Y[:, 0]))
    with pytest.raises(ValueError, match="29 samples, expected 30"):
        GaussianProcess(KERNEL).fit(X, Y[:29])
    with pytest.raises(ValueError, match="rng"):
        GaussianProcess(KERNEL, optimize=True)
    with pytest.raises(ValueError, match="noise_variance"):
        GaussianProcess(KERNEL, noise_variance=0.0)
    with pytest.raises(RuntimeError, match="fit"):
        GaussianProcess(KERNEL).log_marginal_likelihood()


def test_cholesky_raises_jitter_then_gives_up():
    v = np.ones(5) / np.sqrt(5)
    almost = np.eye(5) - (1 + 1e-9) * np.outer(v, v)  # one eigenvalue -1e-9
    L, used = jittered_cholesky(almost, 1e-12)
    assert used > 1e-9 and np.allclose(L @ L.T, almost + used * np.eye(5))
    with pytest.raises(LinAlgError, match="not positive definite"):
        jittered_cholesky(-np.eye(3), 1e-10)


def test_fitted_lengthscales_raise_the_likelihood_and_find_the_relevant_input():
    """y depends on x0 only: the fit shortens x0's length-scale, lengthens the others', keeps the variance."""
    rng = np.random.default_rng(4)
    x = rng.uniform(-1, 1, (120, 3))
    y = np.sin(3 * x[:, 0]) + 0.01 * rng.standard_normal(120)
    start = SEARD(1.5, [4.0, 4.0, 4.0])
    fitted = fit_lengthscales(start, x, y)
    assert fitted.variance == start.variance
    assert fitted.lengthscales[0] < 1.5 < 10 < min(fitted.lengthscales[1:])

    def lml(kernel):
        return GaussianProcess(kernel, noise_variance=1e-2).fit(x, y).log_marginal_likelihood_value_

    assert lml(fitted) > lml(start) + 100
    with pytest.raises(TypeError, match="SEARD"):
        fit_lengthscales(SE(1.0, 1.0), x, y)
