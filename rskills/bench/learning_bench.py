"""CrKR and GP speed (called by ``python -m rskills.bench``).

Two cases, both on 6-D states:

* **CrKR predict + add** at n = 500 samples, 13 outputs (the table-tennis loop: predict the swing for a
  ball state, then learn from the trial). Ours: ``CrKR.predict`` of one state and ``CrKR.add`` of one sample,
  which extends the Cholesky factor of ``K + λC`` by one row (O(n²)). Baseline: the same predict and then
  ``fit`` from scratch on the n + 1 samples (O(n³)). Either one SE-ARD kernel shared by all outputs (the
  headline: one factor, one triangular solve per state) or one kernel per output as in the thesis's code
  (13 factors). States are drawn from the thesis code's launch distribution; kernels use its fitted
  hyper-parameters (docs/reference-values.md §1, converted by σ_f² = v, l_d² = L_d).
* **GP fit** with marginal-likelihood optimisation (eq. 6–7) on 500 points drawn from a known SE-ARD GP:
  L-BFGS-B with the analytic gradient (eq. 7) from the current hyper-parameters and 3 random starts.
  Baseline: the same optimiser from the same starts with finite-difference gradients.
"""

from __future__ import annotations

import statistics

import numpy as np
from scipy.optimize import minimize

from rskills.bench.qpmp_bench import _versus, measure
from rskills.learning import SEARD, CrKR, GaussianProcess, saturating_cost
from rskills.learning.kernels import THESIS_TABLE_TENNIS
from rskills.learning.tasks import LAUNCH_HIGH, LAUNCH_LOW

OUTPUT_LOW = np.array([-2.53, -2.181, -2.007, -1.83, -1.57, -1.57, *[-3.0] * 6, 0.3])
OUTPUT_HIGH = np.array([2.53, 2.0071, 2.007, 1.83, 1.57, 1.57, *[3.0] * 6, 1.7])
LAM = 0.01
"""λ, the thesis's default."""
CRKR_TARGET_SECONDS = 1e-3
GP_TARGET_SECONDS = 2.0
GP_TRUE_LENGTHSCALES = np.array([0.3, 0.5, 0.8, 1.2, 2.0, 3.0])
GP_TRUE_VARIANCE, GP_TRUE_NOISE = 1.0, 0.01


def _summary(times: list[float], warmup: int) -> dict:
    """The keys of ``measure``'s result for a list of per-call times [s]."""
    return {"seconds_median": statistics.median(times), "seconds_min": min(times),
            "seconds_mean": statistics.fmean(times), "repeats": len(times), "warmup": warmup}


def _crkr_data(n: int, d: int, G: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """n launch states (n, d), outputs uniform within the output bounds (n, G), eq. 8 costs of random misses."""
    low, high = np.resize(LAUNCH_LOW, d), np.resize(LAUNCH_HIGH, d)
    states = rng.uniform(low, high, (n, d))
    outputs = rng.uniform(np.resize(OUTPUT_LOW, G), np.resize(OUTPUT_HIGH, G), (n, G))
    costs = saturating_cost(rng.normal(0.0, 0.1, (n, 3)), np.zeros(3))
    return states, outputs, costs


def _crkr_kernels(d: int, G: int, per_output: bool):
    rows = np.resize(THESIS_TABLE_TENNIS, (G, 7))
    kernels = [SEARD.from_code_convention(row[0], np.resize(row[1:], d)) for row in rows]
    return kernels if per_output else kernels[0]


def bench_crkr_add(n: int = 500, d: int = 6, G: int = 13, repeats: int = 200, refit_repeats: int = 10,
                   per_output: bool = False, seed: int = 0) -> dict:
    """CrKR predict (one state) + add (one sample) at n samples, against predict + refit on n + 1 samples.

    Every timed step starts from the same n samples: after each timed predict + add, the new sample is removed
    again (untimed; removing the newest sample only drops the last row of the factor).
    """
    rng = np.random.default_rng(seed)
    states, outputs, costs = _crkr_data(n + repeats + 1, d, G, rng)
    kernels = _crkr_kernels(d, G, per_output)
    model = CrKR(kernels, lam=LAM).fit(states[:n], outputs[:n], costs[:n])

    def step(i: int) -> None:
        model.predict(states[n + i])
        model.add(states[n + i], outputs[n + i], costs[n + i])

    step(repeats)  # warm-up
    model.remove(-1)
    times = []
    for i in range(repeats):
        times.append(measure(lambda i=i: step(i), 1, warmup=0)["seconds_median"])
        model.remove(-1)
    ours = _summary(times, warmup=1)

    def refit() -> CrKR:
        model.predict(states[n])
        return CrKR(kernels, lam=LAM).fit(states[: n + 1], outputs[: n + 1], costs[: n + 1])

    refitted = refit()
    baseline = measure(refit, refit_repeats, warmup=0)
    model.add(states[n], outputs[n], costs[n])
    probes = states[n + 1: n + 21]
    mean, var = model.predict(probes, return_var=True)
    ref_mean, ref_var = refitted.predict(probes, return_var=True)
    kind = f"{G} SE-ARD kernels, one per output (thesis code)" if per_output else "one shared SE-ARD kernel"
    return {
        "title": f"CrKR predict + add at n = {n}, {d}-D states, {G} outputs, {kind}",
        "problem": {"n": n, "d": d, "outputs": G, "lam": LAM, "per_output_kernels": per_output,
                    "states": "thesis code's launch distribution (x, y, z, ẋ, ẏ, ż)",
                    "kernels": "thesis code's SE-ARD hyper-parameters" + ("" if per_output else " (q1 row)"),
                    "costs": "eq. 8 (a = 0.2 m) of N(0, 0.1 m) ball-paddle offsets",
                    "timing": "each step starts at n samples (the added sample is removed again, untimed)"},
        "ours": {"label": "CrKR.predict (1 state) + CrKR.add (O(n²) Cholesky row)", **ours},
        "baselines": {"refit": _versus(ours, baseline, f"CrKR.predict + CrKR.fit on n + 1 = {n + 1} samples")},
        "agreement": {"add_vs_refit_max_abs_mean": float(np.abs(mean - ref_mean).max()),
                      "add_vs_refit_max_abs_var": float(np.abs(var - ref_var).max())},
        "targets": ([] if per_output else
                    [{"text": "ours ≤ 1 ms", "baseline": "refit", "seconds_max": CRKR_TARGET_SECONDS,
                      "met": ours["seconds_median"] <= CRKR_TARGET_SECONDS}]),
    }


def _gp_data(n: int, d: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, SEARD]:
    """n inputs uniform in [-1, 1]^d and outputs drawn from a known SE-ARD GP plus noise."""
    true = SEARD(GP_TRUE_VARIANCE, np.resize(GP_TRUE_LENGTHSCALES, d))
    X = rng.uniform(-1.0, 1.0, (n, d))
    f = np.linalg.cholesky(true(X, X) + 1e-8 * np.eye(n)) @ rng.standard_normal(n)
    return X, f + np.sqrt(GP_TRUE_NOISE) * rng.standard_normal(n), true


def bench_gp_fit(n: int = 500, d: int = 6, n_restarts: int = 3, repeats: int = 3, baseline_repeats: int = 1,
                 seed: int = 0) -> dict:
    """GP ``fit`` with hyper-parameter optimisation (analytic eq. 7 gradient) against finite differences."""
    rng = np.random.default_rng(seed)
    X, y, true = _gp_data(n, d, rng)
    start = SEARD(1.0, np.ones(d))

    def ours_fit() -> GaussianProcess:
        return GaussianProcess(start, noise_variance=0.1, optimize=True, n_restarts=n_restarts,
                               rng=np.random.default_rng(seed)).fit(X, y)

    fitted = ours_fit()
    ours = measure(ours_fit, repeats, warmup=0)
    probe = GaussianProcess(start, noise_variance=0.1).fit(X, y)
    low, high = probe.log_bounds
    restart_rng = np.random.default_rng(seed)
    starts = [probe.theta] + [restart_rng.uniform(low, high, probe.theta.size) for _ in range(n_restarts)]

    def finite_difference_fit() -> float:
        best = np.inf
        for theta0 in starts:
            result = minimize(lambda theta: -probe.log_marginal_likelihood(theta), theta0, method="L-BFGS-B",
                              bounds=[(low, high)] * theta0.size)
            best = min(best, float(result.fun))
        return -best

    fd_lml = finite_difference_fit()
    baseline = measure(finite_difference_fit, baseline_repeats, warmup=0)
    return {
        "title": f"GP fit with marginal-likelihood optimisation, n = {n}, {d}-D SE-ARD, {n_restarts} restarts",
        "problem": {"n": n, "d": d, "n_restarts": n_restarts, "optimiser": "L-BFGS-B, bounded log-params",
                    "data": "inputs U[-1, 1]^d, outputs drawn from a known SE-ARD GP plus noise",
                    "true_lengthscales": true.lengthscales.tolist(), "true_variance": GP_TRUE_VARIANCE,
                    "true_noise_variance": GP_TRUE_NOISE,
                    "fitted_lengthscales": fitted.kernel_.lengthscales.tolist(),
                    "fitted_variance": fitted.kernel_.variance, "fitted_noise_variance": fitted.noise_variance_},
        "ours": {"label": "GaussianProcess(optimize=True).fit, analytic gradient (eq. 7)", **ours},
        "baselines": {"finite_differences": _versus(
            ours, baseline, "same L-BFGS-B from the same starts, finite-difference gradient")},
        "agreement": {"lml_ours": fitted.log_marginal_likelihood_value_, "lml_finite_differences": fd_lml},
        "targets": [{"text": "ours ≤ 2 s", "baseline": "finite_differences", "seconds_max": GP_TARGET_SECONDS,
                     "met": ours["seconds_median"] <= GP_TARGET_SECONDS}],
    }
