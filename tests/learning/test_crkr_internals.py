"""CrKR's speed-ups are bit-identical: the scaled-state cache, the batched rank-one update and deletion, the spare
memory of the dense factor copies (each checked against a fresh computation or the previous algorithm)."""

import math

import numpy as np
import pytest

from rskills.learning import SE, SEARD, CrKR
from rskills.learning.crkr import _delete, _PackedCholesky, _rank_one_update
from rskills.learning.kernels import Kernel

RNG = np.random.default_rng(7)
D, G = 3, 4
KERNELS = [SEARD(1.0 + 0.5 * g, [0.5 + 0.1 * g, 0.9, 1.2 - 0.1 * g]) for g in range(G)]


def same(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.tobytes() == b.tobytes()


def reference_rank_one_update(U, x):
    """The update one factor at a time, as CrKR did before it was batched."""
    m = x.size
    for k in range(m):
        ukk, xk = U[k, k], x[k]
        r = math.hypot(ukk, xk)
        c, s = r / ukk, xk / ukk
        U[k, k] = r
        if k + 1 < m:
            row, rest = U[k, k + 1:], x[k + 1:]
            row += s * rest
            row /= c
            rest *= c
            rest -= s * row


def reference_delete(L, i):
    """The factor of ``L Lᵀ`` without row and column i, as CrKR computed it before (np.delete, then tril)."""
    trailing = L[i + 1:, i + 1:].T.copy()
    reference_rank_one_update(trailing, L[i + 1:, i].copy())
    kept = np.delete(np.delete(L, i, axis=0), i, axis=1)
    kept[i:, i:] = trailing.T
    return np.tril(kept)


def random_factor(n):
    A = RNG.standard_normal((n, n))
    return np.linalg.cholesky(A @ A.T + n * np.eye(n))


def unpacked(factor):
    dense = np.zeros((factor.n, factor.n))
    dense[np.tri(factor.n, dtype=bool)] = factor.packed
    return dense


class Custom(Kernel):
    """A kernel with no scaled form of its own (the base class's identity)."""

    theta = np.zeros(1)

    def with_theta(self, theta):
        return self

    def __call__(self, A, B):
        return np.exp(-np.abs(np.asarray(A)[:, None, 0] - np.asarray(B)[None, :, 0]))

    def diag(self, A):
        return np.ones(len(A))

    def value_and_gradient(self, A):
        return self(A, A), np.zeros((1, len(A), len(A)))


@pytest.mark.parametrize("kernel", [SEARD(1.3, [0.4, 2.0, 0.9]), SE(0.7, 0.8), Custom()], ids=["SEARD", "SE", "base"])
def test_cross_of_scaled_inputs_equals_the_kernel_bit_for_bit(kernel):
    A, B = RNG.uniform(-2, 2, (40, D)), RNG.uniform(-2, 2, (7, D))
    assert same(kernel.cross(kernel.scaled(A), kernel.scaled(B)), kernel(A, B))
    assert same(kernel.cross(kernel.scaled(A)[3:4], kernel.scaled(B)), kernel(A[3:4], B))


def test_batched_rank_one_update_equals_one_factor_at_a_time_and_the_algebra():
    m, F = 30, 5
    U = np.stack([random_factor(m).T for _ in range(F)])
    x = RNG.standard_normal((F, m))
    expected = [(u.T @ u + np.outer(v, v)) for u, v in zip(U, x)]
    one_by_one = U.copy()
    for u, v in zip(one_by_one, x.copy()):
        reference_rank_one_update(u, v)
    batched = U.copy()
    _rank_one_update(batched, x.copy())
    assert same(batched, one_by_one)
    for u, A in zip(batched, expected):
        assert np.allclose(np.triu(u), u) and np.allclose(u.T @ u, A, rtol=1e-12, atol=1e-10)
    single = U[0].copy()  # no batch dimension
    _rank_one_update(single, x[0].copy())
    assert same(single, one_by_one[0])


@pytest.mark.parametrize("dense_cached", [True, False], ids=["dense", "packed"])
@pytest.mark.parametrize("i", [0, 1, 17, 38, 39])
def test_delete_of_several_factors_equals_the_previous_algorithm(i, dense_cached):
    n = 40
    dense = [random_factor(n) for _ in range(3)]
    factors = []
    for L in dense:
        factor = _PackedCholesky(1e-10)
        factor.set_dense(L)
        if not dense_cached:  # the state after an append: packed only
            factor._release()
        factors.append(factor)
    _delete(factors, i)
    for factor, L in zip(factors, dense):
        expected = reference_delete(L, i) if i < n - 1 else L[:-1, :-1]
        assert factor.n == n - 1
        assert same(factor.packed, expected[np.tri(n - 1, dtype=bool)])
        assert same(np.tril(factor.dense()), expected)


def test_the_factors_stay_consistent_through_adds_removes_and_predictions():
    """The dense copies reuse their memory: after every operation each one equals the packed factor, and the
    stored states' scaled form equals a fresh scaling."""
    model = CrKR(KERNELS, lam=0.05)
    model.fit(RNG.uniform(-1, 1, (12, D)), RNG.standard_normal((12, G)), RNG.uniform(0.01, 1, 12))
    test = RNG.uniform(-1, 1, (1, D))
    for step in range(150):
        if step == 60:
            model.retune(kernels=[SEARD(k.variance, k.lengthscales * 1.3) for k in KERNELS], lam=0.2)
        if model.n_samples > 4 and RNG.random() < 0.45:
            model.remove(int(RNG.integers(model.n_samples)))
        else:
            model.add(RNG.uniform(-1, 1, D), RNG.standard_normal(G), float(RNG.uniform(0.01, 1)))
        mean, var = model.predict(test, return_var=True)
        n = model.n_samples
        for g, (kernel, factor) in enumerate(zip(model.kernels, model._factors)):
            assert same(model._scaled[g][:n], kernel.scaled(model.states))
            if factor._dense is not None:
                assert same(np.tril(factor._dense), unpacked(factor))
            V = factor.solve(kernel(model.states, test))  # the kernel evaluated afresh
            assert same(mean[:, g], V.T @ model._B[:n, g])
            assert same(var[:, g], np.maximum(kernel.diag(test) - np.einsum("ij,ij->j", V, V), 0.0))
        L = unpacked(model._factors[0])
        K = model.kernels[0](model.states, model.states)
        np.testing.assert_allclose(L @ L.T, K + model.lam * np.diag(model.costs), atol=1e-8)
