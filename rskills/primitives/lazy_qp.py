"""Dense convex QPs with many inequality rows of which few are active: the thesis's lazy-constraint scheme.

The problem is ``minimise ½ wᵀHw + cᵀw  s.t.  E w = e,  lo ≤ G w ≤ hi`` where G has one row per trajectory sample
and quantity (thousands) and H is small and positive definite. The lazy scheme (Section V.B; the thesis could only
get it from Gurobi: "the solver introduces the constraints only when the current iteration's solution violates
them") solves without the inequality rows, adds every row the solution violates, re-solves, and repeats until no
row is violated. The final point is feasible for the full problem and optimal for a relaxation of it, hence
optimal for the full problem.

Each working set is solved by DAQP, a dual active-set solver for small dense QPs (Arnström et al., 2022), in the
whitened coordinates ``u = R w`` (``H = RᵀR``), where its Hessian is the identity and its set-up is a copy; the
rows are scaled to unit norm so that its tolerances mean the same for every row. Every DAQP answer is checked
against the KKT conditions of its working set; one that fails, and every infeasibility DAQP reports, is solved
again by PIQP, the reference (``solve_full`` hands PIQP every row at once; the lazy answer equals it).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from functools import cached_property

import daqp
import numpy as np
import piqp
from scipy.linalg import cho_factor, solve_triangular
from scipy.linalg.lapack import dtrtrs


class InfeasibleQP(Exception):
    """The constraints of a QP admit no solution."""


class Method(enum.Enum):
    """How a DOF's QP was solved."""

    CLOSED_FORM = "closed form"
    """Equality rows only (or no limit broken by the equality-only minimiser): one cached KKT solve."""
    LAZY = "lazy, DAQP"
    """The lazy scheme, every working set solved by DAQP."""
    LAZY_PIQP = "lazy, PIQP"
    """The lazy scheme, at least one working set re-solved by PIQP (DAQP's answer failed its KKT check)."""
    FULL = "full, PIQP"
    """Every finite row handed to PIQP at once (the baseline and reference)."""


@dataclass(frozen=True)
class QPResult:
    """Solution of one QP.

    Attributes
    ----------
    x : ndarray, shape (n,)
        Minimiser.
    rows : ndarray of int
        Indices of the inequality rows handed to the solver (all finite rows for a full solve).
    rounds : int
        Number of working sets solved.
    method : Method
        Which solver gave ``x``.
    row_values : ndarray, shape (r,), optional
        ``G x`` for every row, when the solver computed it (the lazy scheme's last check does).
    """

    x: np.ndarray
    rows: np.ndarray
    rounds: int
    method: Method
    row_values: np.ndarray | None = None


PIQP_EPS = 1e-10
"""PIQP's absolute tolerance (relative tolerance off)."""


def solve_piqp(H, c, E, e, G, lo, hi, eps: float = PIQP_EPS) -> np.ndarray:
    """``argmin ½ xᵀHx + cᵀx  s.t.  E x = e,  lo ≤ G x ≤ hi`` by PIQP's dense solver; G may have no rows.

    Raises
    ------
    InfeasibleQP
        If PIQP reports the problem infeasible or does not converge.
    """
    solver = piqp.DenseSolver()
    solver.settings.eps_abs = eps
    solver.settings.eps_rel = 0.0
    solver.settings.max_iter = 500
    if G is not None and G.shape[0] == 0:
        G = lo = hi = None
    solver.setup(np.asfortranarray(H), c, np.asfortranarray(E), e,
                 None if G is None else np.asfortranarray(G), lo, hi)
    status = solver.solve()
    if status in (piqp.PIQP_PRIMAL_INFEASIBLE, piqp.PIQP_DUAL_INFEASIBLE):
        raise InfeasibleQP(f"PIQP reports {status.name}")
    if status != piqp.PIQP_SOLVED:
        raise InfeasibleQP(f"PIQP did not converge: {status.name}")
    return np.array(solver.result.x)


def solve_full(H, C, E, B, G, LO, HI, eps: float = PIQP_EPS) -> list[QPResult | InfeasibleQP]:
    """Solve each of a batch of QPs (arguments as ``LimitedQP``, batched by column) with every finite row at once.

    The baseline the lazy scheme is measured against, and its reference.
    """
    outcome: list = []
    for k in range(C.shape[1]):
        keep = np.flatnonzero(np.isfinite(LO[:, k]) | np.isfinite(HI[:, k]))
        try:
            x = solve_piqp(H, C[:, k], E, B[:, k], G[keep], LO[keep, k], HI[keep, k], eps)
            outcome.append(QPResult(x, keep, 1, Method.FULL))
        except InfeasibleQP as error:
            outcome.append(error)
    return outcome


@dataclass(frozen=True)
class LimitedQP:
    """The shared part of a batch of QPs ``min ½ wᵀHw + cᵀw  s.t.  E w = e,  lo ≤ G w ≤ hi``.

    Parameters
    ----------
    hessian : ndarray, shape (n, n)
        H, positive definite.
    equality : ndarray, shape (m, n)
        E, linearly independent rows.
    rows : ndarray, shape (r, n)
        G, every inequality row.
    groups : ndarray of int, shape (r,)
        Rows of one group are consecutive samples of one quantity (a neighbourhood stays within its group).
    candidate : ndarray of bool, shape (r,)
        Rows that may enter a working set. The others are known, by construction, to be fixed by the equality
        rows; the caller checks them against their bounds directly.
    likely_active : ndarray of bool, shape (r,)
        Rows likely to be active at the solution when they are violated: DAQP starts with them active when they
        join a working set. A guess, not a constraint; all False makes every working set start cold.
    differenced : int
        The last ``differenced`` rows are the backward differences of the ``differenced + 1`` rows before them,
        divided by ``steps`` (eq. 26's jerk rows): their values are computed from those rows' values.
    steps : ndarray, shape (differenced,), optional
        The divisors of the differenced rows (positive).
    """

    hessian: np.ndarray
    equality: np.ndarray
    rows: np.ndarray
    groups: np.ndarray
    candidate: np.ndarray
    likely_active: np.ndarray
    differenced: int = 0
    steps: np.ndarray | None = None

    @cached_property
    def factor(self) -> np.ndarray:
        """R, upper triangular, with ``H = RᵀR``, shape (n, n)."""
        upper, _ = cho_factor(self.hessian, lower=False)
        return np.triu(upper)

    def whiten_rows(self, rows: np.ndarray) -> np.ndarray:
        """``rows R⁻¹``: rows acting on ``w`` as rows acting on ``u = R w``, shape (k, n)."""
        return solve_triangular(self.factor, rows.T, trans="T", lower=False).T

    @cached_property
    def identity(self) -> np.ndarray:
        """The whitened Hessian, ``R⁻ᵀ H R⁻¹ = I``, shape (n, n)."""
        return np.eye(self.hessian.shape[0])

    @cached_property
    def white_rows(self) -> np.ndarray:
        """``G R⁻¹``, shape (r, n)."""
        return self.whiten_rows(self.rows)

    @cached_property
    def _white_base_t(self) -> np.ndarray:
        """``(G R⁻¹)ᵀ`` without the differenced rows, C-contiguous, shape (n, r - differenced)."""
        return np.ascontiguousarray(self.white_rows[: self.rows.shape[0] - self.differenced].T)

    def white_values(self, U: np.ndarray) -> np.ndarray:
        """``G R⁻¹ U``: every row's value at the whitened points ``U`` (n, K), shape (K, r)."""
        d = self.differenced
        values = np.empty((U.shape[1], self.rows.shape[0]))
        base = values[:, : values.shape[1] - d]
        np.matmul(U.T, self._white_base_t, out=base)
        if d:
            np.divide(np.diff(base[:, -(d + 1):], axis=1), self.steps, out=values[:, values.shape[1] - d:])
        return values

    @cached_property
    def row_norms(self) -> np.ndarray:
        """Euclidean norms of ``G R⁻¹``'s rows, shape (r,); positive for every candidate row by construction."""
        # The guard never binds for a candidate row (their norms are ≥ ~dt² here); it keeps 0/0 out of the others.
        return np.maximum(np.linalg.norm(self.white_rows, axis=1), np.finfo(float).tiny)

    @cached_property
    def daqp_rows(self) -> np.ndarray:
        """``[E R⁻¹; G R⁻¹]`` with unit-norm rows, C-contiguous, shape (m + r, n): what DAQP gets, equality rows
        first, so that a working set's rows are one gather of its slots (the multipliers' layout)."""
        return np.concatenate([self.white_equality[0], self.white_rows / self.row_norms[:, None]])

    @property
    def unit_rows(self) -> np.ndarray:
        """``G R⁻¹`` with unit-norm rows, shape (r, n) (a view of ``daqp_rows``)."""
        return self.daqp_rows[self.equality.shape[0]:]

    @cached_property
    def white_equality(self) -> tuple[np.ndarray, np.ndarray]:
        """``E R⁻¹`` with unit-norm rows, shape (m, n), and the norms it was divided by, shape (m,)."""
        white = self.whiten_rows(self.equality)
        norms = np.linalg.norm(white, axis=1)  # positive: E has full row rank (checked where it is built)
        return white / norms[:, None], norms


def _kkt_certified(u, c, A, lam, low, high, tol: float) -> bool:
    """Whether ``(u, λ)`` meets the KKT conditions of ``min ½|u|² + cᵀu  s.t.  low ≤ A u ≤ high``.

    DAQP's convention: ``u + c + Aᵀλ = 0``, λ > 0 on an active upper bound, λ < 0 on a lower one (equality rows:
    either sign). Checked: stationarity, feasibility and complementarity, each to ``tol`` relative to the size of
    the terms; no test hangs on a multiplier being exactly zero.
    """
    values = A @ u
    scale = 1.0 + np.abs(c).max() + np.abs(u).max()
    stationarity = np.abs(u + c + lam @ A).max()
    upper_slack, lower_slack = high - values, values - low
    feasibility = -min(upper_slack.min(), lower_slack.min(), 0.0)
    # the slack of the bound λ's sign points at
    complementarity = np.abs(lam * np.where(lam > 0, upper_slack, lower_slack)).max()
    return bool(stationarity <= tol * scale and feasibility <= tol * scale and complementarity <= tol * scale**2)


@dataclass(frozen=True)
class _WorkingSet:
    """One DOF's working-set problem in whitened, row-scaled form, as DAQP takes it."""

    A: np.ndarray
    low: np.ndarray
    high: np.ndarray
    sense: np.ndarray


def _working_set(qp: LimitedQP, rows: np.ndarray, e: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> _WorkingSet:
    _, equality_norms = qp.white_equality
    norms = qp.row_norms[rows]
    # One gather (``take`` into a slice of a larger array costs twice as much: it buffers the copy).
    A = qp.daqp_rows.take(np.concatenate([np.arange(e.size), e.size + rows]), axis=0)
    target = e / equality_norms
    sense = np.zeros(A.shape[0], dtype=np.int32)
    sense[: e.size] = 5  # DAQP: equality constraint
    return _WorkingSet(A, np.concatenate([target, lo[rows] / norms]), np.concatenate([target, hi[rows] / norms]),
                       sense)


KKT_TOL = 1e-10
"""Relative tolerance of the KKT check of a DAQP answer (its residuals measure ~1e-14 on the bench's hard case)."""

DAQP_SETTINGS = {"primal_tol": 1e-10, "iter_limit": 2000}
"""DAQP's settings for a working set: feasibility to 1e-10 in the scaled rows' units (distance in u)."""


def _solve_working_set(qp: LimitedQP, c_white: np.ndarray, c: np.ndarray, e: np.ndarray, lo: np.ndarray,
                       hi: np.ndarray, rows: np.ndarray, dual_start: np.ndarray
                       ) -> tuple[np.ndarray, np.ndarray, Method]:
    """One working set: DAQP in whitened coordinates, checked; PIQP when DAQP fails its check or says infeasible.

    ``dual_start`` (m + len(rows),) are the multipliers of the previous working set's rows (0 for new rows): DAQP
    starts from the active set they mark. Returns ``u`` (n,), the multipliers (0 after PIQP) and the method.
    Raises InfeasibleQP when PIQP confirms that the working set is infeasible.
    """
    ws = _working_set(qp, rows, e, lo, hi)
    u, _, flag, info = daqp.solve(qp.identity, c_white, ws.A, ws.high, ws.low, ws.sense, dual_start=dual_start,
                                  **DAQP_SETTINGS)
    if flag >= 1:
        u, lam = np.asarray(u), np.asarray(info["lam"])
        if _kkt_certified(u, c_white, ws.A, lam, ws.low, ws.high, KKT_TOL):
            return u, lam, Method.LAZY
    w = solve_piqp(qp.hessian, c, qp.equality, e, qp.rows[rows], lo[rows], hi[rows])
    return qp.factor @ w, np.zeros(ws.A.shape[0]), Method.LAZY_PIQP


def _solve_upper(R: np.ndarray, B: np.ndarray, transposed: bool = False) -> np.ndarray:
    """``R⁻¹ B`` (or ``R⁻ᵀ B``) for the upper triangular ``R`` (n, n) and ``B`` (n, K), by LAPACK's trtrs.

    SciPy's ``solve_triangular`` does the same after input checks that cost more than the solve at these sizes;
    ``R.T`` is the lower triangle in Fortran order, which LAPACK reads without a copy.
    """
    x, info = dtrtrs(R.T, B, lower=1, trans=int(not transposed))
    if info != 0:  # a zero on R's diagonal: never for a Cholesky factor
        raise np.linalg.LinAlgError(f"triangular solve failed (LAPACK info {info})")
    return x


def solve_lazy(qp: LimitedQP, C: np.ndarray, B: np.ndarray, LO: np.ndarray, HI: np.ndarray, X0: np.ndarray,
               values0: np.ndarray, *, neighbourhood: int = 0, tol: float = 1e-7,
               max_rounds: int = 30) -> list[QPResult | InfeasibleQP]:
    """Solve K QPs that share ``qp`` by the lazy scheme, one working set per DOF and round.

    Problem k is ``minimise ½ wᵀHw + C[:, k]ᵀw  s.t.  E w = B[:, k],  LO[:, k] ≤ G w ≤ HI[:, k]``.

    Parameters
    ----------
    qp : LimitedQP
        H, E, G, the groups and which rows may enter a working set.
    C : ndarray, shape (n, K)
        Linear costs.
    B : ndarray, shape (m, K)
        Equality right-hand sides.
    LO, HI : ndarray, shape (r, K)
        Bounds on ``G w``; ±inf means none.
    X0 : ndarray, shape (n, K)
        The equality-only minimisers (closed form, see ``qpmp.py``).
    values0 : ndarray, shape (r, K)
        ``G @ X0``.
    neighbourhood : int
        Rows added on either side of a violated row, within its group.
    tol : float
        A row is violated when it leaves its bounds by more than ``tol`` (in its own unit).
    max_rounds : int
        After this many rounds every remaining finite candidate row is added, which always terminates.

    Returns
    -------
    list
        Per problem, its QPResult (``x`` the weights w), or the InfeasibleQP of a working set that admits no
        solution (then neither does the full problem).
    """
    C_white = _solve_upper(qp.factor, C, transposed=True)
    U = qp.factor @ X0
    K, m = U.shape[1], qp.equality.shape[0]
    # Per problem, its rows' bounds widened by tol, in (K, r) layouts. A row that joins the working set (and every
    # fixed row) gets ±inf, so that "violated" is two comparisons and a row never joins twice.
    widen = np.where(qp.candidate, tol, np.inf)
    above, below = np.add(HI.T, widen, order="C"), np.subtract(LO.T, widen, order="C")
    in_set = np.zeros(above.shape, dtype=bool)
    values = np.array(values0.T, dtype=float, order="C")
    multipliers = np.zeros((K, m + qp.rows.shape[0]))  # equality rows first, then G's rows
    outcome: list = [None] * K
    methods = [Method.LAZY] * K
    rounds, pending = 0, list(range(K))
    while pending:
        unfinished = []
        # Every DOF's rows at once (a done DOF's row is not read): cheaper than gathering the open DOFs first.
        if rounds < max_rounds:
            violated = (values > above) | (values < below)
        else:
            violated = np.isfinite(above) | np.isfinite(below)
        for k in pending:
            new = np.flatnonzero(violated[k])
            if new.size == 0:
                outcome[k] = rounds  # solved: its result is assembled below
                continue
            if neighbourhood:
                new = _with_neighbours(qp, new, neighbourhood, np.isfinite(above[k]) | np.isfinite(below[k]))
            _guess_active(multipliers[k, m:], new, values[k, new] - above[k, new], qp.likely_active)
            in_set[k, new] = True
            above[k, new], below[k, new] = np.inf, -np.inf
            rows = np.flatnonzero(in_set[k])
            slots = np.concatenate([np.arange(m), m + rows])
            try:
                U[:, k], lam, method = _solve_working_set(qp, C_white[:, k], C[:, k], B[:, k], LO[:, k], HI[:, k],
                                                          rows, multipliers[k, slots])
            except InfeasibleQP as error:
                outcome[k] = error
                continue
            multipliers[k, slots] = lam
            if method is Method.LAZY_PIQP:
                methods[k] = method
            unfinished.append(k)
        pending = unfinished
        if pending:
            values[pending] = qp.white_values(U[:, pending])
        rounds += 1
    X = _solve_upper(qp.factor, U)
    return [result if isinstance(result, InfeasibleQP)
            else QPResult(X[:, k], np.flatnonzero(in_set[k]), result, methods[k], values[k])
            for k, result in enumerate(outcome)]


def _guess_active(multipliers: np.ndarray, new: np.ndarray, over: np.ndarray, likely_active: np.ndarray) -> None:
    """DAQP's dual start for a round's new rows: those that ``likely_active`` (r,) marks start active.

    ``multipliers`` (r,) are the rows' multipliers, written in place: ±1, the sign of the bound a guessed row breaks
    (DAQP reads only the signs). New rows have never been in a working set, so they carry none yet. ``over``
    (len(new),) is how far each new row lies above its upper bound (negative for one below its lower bound). A
    guess only shortens DAQP's search; its answer is KKT-checked either way.
    """
    guessed = likely_active[new]
    multipliers[new[guessed]] = np.where(over[guessed] > 0, 1.0, -1.0)


def _with_neighbours(qp: LimitedQP, new: np.ndarray, neighbourhood: int, open_rows: np.ndarray) -> np.ndarray:
    """``new`` and the rows up to ``neighbourhood`` samples either side of each in its group that are
    ``open_rows`` (bounded candidates not yet in the working set), as sorted indices."""
    near = new[:, None] + np.arange(-neighbourhood, neighbourhood + 1)
    inside = (near >= 0) & (near < open_rows.size)
    near = np.clip(near, 0, open_rows.size - 1)
    keep = inside & (qp.groups[near] == qp.groups[new][:, None]) & open_rows[near]
    return np.unique(near[keep])
