"""ANMS (Algorithm 2) speed: ours against the naive O(n²) algorithm the thesis's code ran.

Data: states uniform in the 6-D unit cube (the hardest case for k-d trees; the table-tennis launch states are
effectively 5-D), costs uniform in [0, 1), budget 500 (docs/reference-values.md §1), seed 0.

* :func:`bench_anms` — one selection from scratch at n = 100,000: ``anms`` (divide and conquer with SciPy
  k-d trees and budget pruning) against ``anms_naive`` (Algorithm 2 as written). The naive version is timed
  at small n and a quadratic fitted to those times is **extrapolated** to n; the extrapolation is labelled.
* :func:`bench_incremental_anms` — what the learning loop pays per new sample at n ≈ 10,000:
  ``IncrementalANMS.add`` against recomputing from scratch (the thesis's code: the naive algorithm after every
  sample; and our ``anms``).
"""

from __future__ import annotations

import numpy as np

from rskills.bench.qpmp_bench import _versus, measure
from rskills.learning.anms import anms, anms_naive
from rskills.learning.anms_incremental import IncrementalANMS

SEED = 0


def _data(n: int, d: int, seed: int = SEED) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.random((n, d)), rng.random(n)


def bench_anms(n: int = 100_000, d: int = 6, budget: int = 500, repeats: int = 5,
               naive_sizes: tuple[int, ...] = (1000, 2000, 4000, 8000), naive_repeats: int = 3) -> dict:
    """``anms`` at n samples against ``anms_naive`` timed at ``naive_sizes`` and extrapolated to n."""
    states, costs = _data(n, d)
    ours = measure(lambda: anms(states, costs, budget), repeats, warmup=1)
    measured, agree = {}, True
    for size in naive_sizes:
        S, c = states[:size], costs[:size]
        measured[size] = measure(lambda S=S, c=c: anms_naive(S, c, budget), naive_repeats, warmup=0)
        agree &= bool(np.array_equal(anms(S, c, budget), anms_naive(S, c, budget)))
    sizes = np.array(naive_sizes, dtype=float)
    fits = {key: np.polyfit(sizes, [measured[s][key] for s in naive_sizes], 2)
            for key in ("seconds_median", "seconds_min", "seconds_mean")}
    extrapolated = {key: float(np.polyval(coef, n)) for key, coef in fits.items()}
    baseline = {**extrapolated, "repeats": naive_repeats, "extrapolated": True,
                "measured_seconds_median": {str(s): measured[s]["seconds_median"] for s in naive_sizes},
                "quadratic_fit_seconds_median": fits["seconds_median"].tolist(),
                "note": (f"EXTRAPOLATED to n={n}: a quadratic in n fitted to the naive times at n = "
                         f"{', '.join(map(str, naive_sizes))}; not measured at n={n}")}
    target = 1.0
    return {
        "title": f"ANMS (Algorithm 2), n={n:,} samples, {d}-D, budget {budget}",
        "problem": {"n": n, "d": d, "budget": budget, "seed": SEED,
                    "states": f"uniform in [0, 1)^{d}", "costs": "uniform in [0, 1)",
                    "naive_sizes": list(naive_sizes)},
        "ours": {"label": "anms: divide and conquer over cost order, SciPy k-d trees, budget pruning", **ours},
        "baselines": {"naive_extrapolated": _versus(
            ours, baseline, f"anms_naive, O(n²) (Algorithm 2 / thesis code), quadratic fit extrapolated to n={n}",
            same_selection_as_ours_at_measured_sizes=agree)},
        "agreement": {"naive_equals_ours_at_measured_sizes": float(agree)},
        "targets": [{"text": "ours ≤ 1 s at n = 100,000 (6-D)", "baseline": "naive_extrapolated",
                     "seconds_max": target, "met": ours["seconds_median"] <= target}],
    }


def bench_incremental_anms(n: int = 10_000, d: int = 6, budget: int = 500, repeats: int = 1000,
                           scratch_repeats: int = 3) -> dict:
    """Per new sample at n samples: ``IncrementalANMS.add`` against recomputing the subset from scratch."""
    states, costs = _data(n + repeats + 1, d, seed=SEED + 1)
    incremental = IncrementalANMS(budget)
    for i in range(n):
        incremental.add(states[i], costs[i])
    stream = iter(range(n, n + repeats + 1))

    def add() -> None:
        i = next(stream)
        incremental.add(states[i], costs[i])

    ours = measure(add, repeats, warmup=1)
    m = incremental.n_samples
    agree = bool(np.array_equal(incremental.selected, np.sort(anms(states[:m], costs[:m], budget))))
    S, c = states[:n], costs[:n]
    naive = measure(lambda: anms_naive(S, c, budget), scratch_repeats, warmup=0)
    fast = measure(lambda: anms(S, c, budget), scratch_repeats, warmup=1)
    return {
        "title": f"ANMS update per new sample at n≈{n:,}, {d}-D, budget {budget}",
        "problem": {"n_start": n, "n_end": m, "d": d, "budget": budget, "seed": SEED + 1,
                    "states": f"uniform in [0, 1)^{d}", "costs": "uniform in [0, 1)"},
        "ours": {"label": "IncrementalANMS.add (radii and subset updated in place)", **ours},
        "baselines": {
            "naive_from_scratch": _versus(ours, naive, "anms_naive from scratch after every sample (thesis code)"),
            "anms_from_scratch": _versus(ours, fast, "anms from scratch after every sample"),
        },
        "agreement": {"incremental_equals_anms_from_scratch": float(agree)},
        "targets": [],
    }
