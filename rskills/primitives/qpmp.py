"""Quadratic Program Motion Primitives, QPMP (Section V, eq. 16–26).

The desired trajectory's acceleration is a weighted sum of Gaussians in time (eq. 16); its velocity and position
follow by exact integration (eq. 17). The weights minimise the squared difference to the time-scaled
demonstration's acceleration (eq. 18, in standard form eq. 20–24) subject to the start and end state (eq. 22),
optional via-points, and optional limits on position, velocity, acceleration (eq. 25) and jerk (eq. 26) at every
sample.

Time scaling (eq. 18). With the demonstration's duration ``T_d`` and the new duration ``t_f``, the target
acceleration is ``a(t) = d̈(t T_d / t_f) (T_d / t_f)²``. In normalised time ``s = t / t_f`` the basis is the same
for every duration, so the invariant ``θ_j = ∫₀¹ φ_j(s) d̈(s T_d) ds`` is computed once from the demonstration and
the cost ``½ wᵀ Ψ₁ w - (T_d/t_f)² θᵀ w`` (eq. 20 divided by ``2 t_f``) only rescales with the duration.

Accuracy. The Gram matrix Ψ and the integrals ψ′, ψ″ are exact (``basis.py``); θ is a trapezoidal quadrature on
the demonstration's samples up to the cut, accurate to O(dt²) for a smooth demonstration.

Solvers. Without limits the solution is one cached KKT solve. With limits, the thesis's lazy scheme hands a
maintained dense QP solver, DAQP, only the rows that matter (``lazy_qp.py``); PIQP solves the full problem
(``lazy=False``) and is the reference the lazy answer equals. Limit rows that the start, end and via-points fix
are checked directly (``qpmp_plan.py``).
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np

from rskills.primitives.basis import GaussianBasis
from rskills.primitives.lazy_qp import InfeasibleQP, Method, QPResult, solve_full, solve_lazy
from rskills.primitives.qpmp_plan import QUANTITIES, Plan, build_plan
from rskills.primitives.trajectory import Trajectory, per_dof


class QPMPInfeasibleError(ValueError):
    """No trajectory meets the constraints of one DOF.

    Attributes
    ----------
    dof : int
        The DOF whose problem is infeasible.
    constraints : tuple of str
        The constraint sets of that problem, e.g. ``("start", "end", "via-points", "position")``.
    """

    def __init__(self, dof: int, constraints: tuple[str, ...], reason: str):
        self.dof = dof
        self.constraints = constraints
        super().__init__(f"QPMP is infeasible for DOF {dof} with constraints {', '.join(constraints)}: {reason}")


@dataclass(frozen=True)
class ViaPoint:
    """A position and/or velocity to pass at time ``time`` [s] after the start, per DOF (shape (D,) or scalar)."""

    time: float
    position: np.ndarray | float | None = None
    velocity: np.ndarray | float | None = None


@dataclass(frozen=True)
class Limits:
    """Bounds ``(lower, upper)`` per quantity, each a scalar or an array of shape (D,); ``None`` = unbounded.

    Units: position [rad], velocity [rad/s], acceleration [rad/s²], jerk [rad/s³]; the jerk of eq. 26 is the
    backward difference of the acceleration divided by the sample step.
    """

    position: tuple | None = None
    velocity: tuple | None = None
    acceleration: tuple | None = None
    jerk: tuple | None = None

    @classmethod
    def symmetric(cls, position=None, velocity=None, acceleration=None, jerk=None) -> Limits:
        """Limits ``±value`` for each quantity given."""
        def pair(v):
            return None if v is None else (-np.asarray(v, dtype=float), np.asarray(v, dtype=float))
        return cls(pair(position), pair(velocity), pair(acceleration), pair(jerk))

    def named(self) -> dict[str, tuple]:
        """The quantities that are bounded, by name."""
        return {name: getattr(self, name) for name in QUANTITIES if getattr(self, name) is not None}


@dataclass(frozen=True)
class QPMPSolution:
    """A generated trajectory and how it was found.

    Attributes
    ----------
    trajectory : Trajectory
        The desired trajectory g(t) at the samples, shape (T, D).
    weights : ndarray, shape (N, D)
        Basis weights w of eq. 16 [rad/s²].
    basis : GaussianBasis
        The basis over ``[0, t_f]`` [s].
    rows : tuple of ndarray
        Per DOF, the inequality rows of the final working set (empty when no limit was active).
    rounds : tuple of int
        Per DOF, working sets solved (0 when the closed-form solution met every limit).
    methods : tuple of Method
        Per DOF, how it was solved (``lazy_qp.Method``).
    """

    trajectory: Trajectory
    weights: np.ndarray
    basis: GaussianBasis
    rows: tuple = ()
    rounds: tuple = ()
    methods: tuple = ()


@dataclass
class QPMP:
    """A motion primitive imitating a demonstration's acceleration profile by convex QP (Section V).

    Parameters
    ----------
    demo : Trajectory
        The demonstration; only its accelerations and duration are used (smooth them first, ``demo.py``). It needs
        at least two samples per spacing of the Gaussians' centres.
    n_basis : int
        Number of Gaussians N (100 in the thesis's code, 30 in Fig. 3).
    dt : float
        Sample step of generated trajectories [s].
    accel_off_fraction : float
        Final fraction of the movement over which the acceleration is switched off (Section VI.B): the basis
        spans ``[0, (1 - fraction) t_f]`` and is cut there, so the final velocity is held exactly over the last
        part.
    lazy : bool
        Solve limited problems with the thesis's lazy constraints (default): the rows the current solution
        violates join a working set, solved by DAQP (``lazy_qp.py``). With ``False`` every row goes to PIQP at
        once (the baseline and reference).
    neighbourhood : int
        Rows added on either side of a violated sample in the lazy scheme.
    tol : float
        A limit counts as violated when it is exceeded by more than ``tol`` (in its own unit).
    max_plans : int
        Durations whose matrices are kept (least recently used dropped first); each costs a few MB.

    Raises
    ------
    ValueError
        If ``demo`` is not a Trajectory or is too coarse for the basis, or a parameter is out of range.
    """

    demo: Trajectory
    n_basis: int = 100
    dt: float = 0.001
    accel_off_fraction: float = 0.0
    lazy: bool = True
    neighbourhood: int = 0
    tol: float = 1e-7
    max_plans: int = 32
    _plans: OrderedDict = field(default_factory=OrderedDict, init=False, repr=False)
    _limit_tables: dict = field(default_factory=dict, init=False, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.demo, Trajectory):
            raise ValueError(f"demo must be a Trajectory (rskills.primitives.trajectory), got "
                             f"{type(self.demo).__name__}; build one with demo.differentiate(t, q)")
        if not 0.0 <= self.accel_off_fraction < 1.0:
            raise ValueError(f"accel_off_fraction must be in [0, 1), got {self.accel_off_fraction}")
        if not self.dt > 0:
            raise ValueError(f"dt must be positive, got {self.dt}")
        if not self.neighbourhood >= 0:
            raise ValueError(f"neighbourhood must be >= 0, got {self.neighbourhood}")
        self._cut = 1.0 - self.accel_off_fraction
        self._unit_basis = GaussianBasis.in_time(self.n_basis, 0.0, self._cut)
        s = (self.demo.t - self.demo.t[0]) / self.demo.duration
        coarsest = self._cut / (2 * (self.n_basis - 1))
        if np.diff(s).max() > coarsest:
            raise ValueError(
                f"the demonstration is too coarse for a {self.n_basis}-Gaussian basis: its {s.size} samples are up "
                f"to {np.diff(s).max():.3g} of the movement apart, and the basis needs at most {coarsest:.3g} "
                f"(two samples per spacing of the centres)")
        self.theta = self._theta(s)
        self._unit_hessian = self._unit_basis.gram(0.0, self._cut)

    def _theta(self, s: np.ndarray) -> np.ndarray:
        """``θ_j = ∫₀^{s_c} φ_j(s) d̈(s T_d) ds`` (eq. 20), shape (N, D), by the trapezoid rule on the demonstration's
        samples up to the cut ``s_c`` exactly: O(Δs²) for a smooth demonstration, the last piece ending on d̈
        interpolated linearly at the cut."""
        inside = s < self._cut
        at_cut = np.array([np.interp(self._cut, s, column) for column in self.demo.qdd.T])
        s_in = np.append(s[inside], self._cut)
        qdd_in = np.vstack([self.demo.qdd[inside], at_cut])
        return np.trapezoid(self._unit_basis(s_in)[:, :, None] * qdd_in[:, None, :], s_in, axis=0)

    @property
    def dofs(self) -> int:
        """Number of DOFs D."""
        return self.demo.dofs

    @property
    def cached_plans(self) -> tuple[tuple, ...]:
        """The keys ``(t_f, via-point rows)`` of the cached plans, least recently used first."""
        return tuple(self._plans)

    def plan(self, tf: float, via_times: tuple[tuple[float, bool, bool], ...] = ()) -> Plan:
        """The cached matrices for duration ``tf`` [s] and via-point rows ``(time, has_position, has_velocity)``."""
        key = (float(tf), via_times)
        if key in self._plans:
            self._plans.move_to_end(key)
            return self._plans[key]
        plan = build_plan(self._unit_basis, self._unit_hessian, self._cut, self.theta, self.demo.duration, float(tf),
                          self.dt, via_times)
        self._plans[key] = plan
        if len(self._plans) > self.max_plans:  # least recently used first: a learning loop's durations vary
            self._plans.popitem(last=False)
        return plan

    # --- generation ---------------------------------------------------------------------------------------

    def generate(self, p0, v0, pf, vf, tf: float, *, via: tuple[ViaPoint, ...] = (),
                 limits: Limits | None = None) -> QPMPSolution:
        """Solve eq. 24 (with eq. 25–26 when ``limits`` are given) for all DOFs.

        Parameters
        ----------
        p0, v0 : float or ndarray, shape (D,)
            Start position [rad] and velocity [rad/s] at t = 0.
        pf, vf : float or ndarray, shape (D,)
            Final position [rad] and velocity [rad/s] at ``tf``.
        tf : float
            Duration [s]. Samples are ``linspace(0, tf, round(tf/dt) + 1)``.
        via : sequence of ViaPoint
            Intermediate positions and/or velocities.
        limits : Limits, optional
            Bounds enforced at every sample.

        Raises
        ------
        QPMPInfeasibleError
            If a DOF's constraints admit no trajectory (naming the DOF, the constraint sets and, for a limit the
            goal itself breaks, the sample).
        ValueError
            If an argument is not finite, has the wrong shape, or ``tf`` is not positive.
        """
        D = self.dofs
        p0, v0, pf, vf = (per_dof(n, v, D) for n, v in (("p0", p0), ("v0", v0), ("pf", pf), ("vf", vf)))
        via_key = tuple((float(v.time), v.position is not None, v.velocity is not None) for v in via)
        plan = self.plan(float(tf), via_key)
        targets = [(pf, True), (vf, False)]
        for v in via:
            if v.position is not None:
                targets.append((per_dof("via-point position", v.position, D), True))
            if v.velocity is not None:
                targets.append((per_dof("via-point velocity", v.velocity, D), False))
        target = np.stack([value for value, _ in targets])  # (m, D)
        # Equality right-hand sides of eq. 22: what the weights must add to the free motion p0 + t v0.
        rhs = np.where(plan.equality_is_position[:, None],
                       target - p0 - plan.equality_times[:, None] * v0, target - v0)
        weights = plan.free + plan.response @ rhs
        motion = plan.motion_free + (plan.motion_response @ rhs).reshape(plan.motion_free.shape)  # (3, T, D)
        rows: list[np.ndarray] = [np.empty(0, dtype=int)] * D
        rounds = [0] * D
        methods = [Method.CLOSED_FORM] * D
        if limits is not None and limits.named():
            sets = ("start", "end") + (("via-points",) if via else ()) + tuple(limits.named())
            lo, hi = self._bounds(limits, plan, p0, v0)
            self._check_fixed_rows(plan, rhs, lo, hi, p0, v0, sets)
            values = plan.row_values(motion)
            T = plan.t.size
            for dof, result in self._solve_limited(plan, rhs, weights, values, lo, hi, sets):
                weights[:, dof] = result.x
                rows[dof], rounds[dof], methods[dof] = result.rows, result.rounds, result.method
                # The limit rows begin with the motion's (qpmp_plan.py): the last check's values are the motion.
                motion[:, :, dof] = (plan.motion_rows @ result.x if result.row_values is None
                                     else result.row_values[: 3 * T].reshape(3, T))
        q = p0 + plan.t[:, None] * v0 + motion[0]
        # Finite by construction from validated inputs: skip re-validating 4 × T × D samples on this hot path.
        trajectory = Trajectory.unchecked(plan.t, q, v0 + motion[1], motion[2])
        return QPMPSolution(trajectory, weights, plan.basis, tuple(rows), tuple(rounds), tuple(methods))

    # --- limits (eq. 25–26) -------------------------------------------------------------------------------

    def _bounds(self, limits: Limits, plan: Plan, p0, v0) -> tuple[np.ndarray, np.ndarray]:
        """Bounds on ``plan.limit_rows @ w``, shape (4T-1, D) each: the limits minus each row's free part.

        A row's quantity is its ``limit_rows @ w`` plus the free motion's part, ``p0 + t v0`` for positions, ``v0``
        for velocities and 0 otherwise (``_free_part``); the bounds are the limits minus it, ±inf where unbounded.
        """
        T = plan.t.size
        table_lo, table_hi = self._limit_table(limits, T)
        position_free = p0 + plan.t[:, None] * v0
        lo, hi = table_lo.copy(), table_hi.copy()
        for bounds in (lo, hi):
            bounds[:T] -= position_free
            bounds[T: 2 * T] -= v0
        return lo, hi

    def _limit_table(self, limits: Limits, T: int) -> tuple[np.ndarray, np.ndarray]:
        """The limits row by row, (4T-1, D) each, validated once per value of ``limits`` and sample count."""
        per_quantity = []
        for name in QUANTITIES:
            low, high = getattr(limits, name) or (None, None)
            per_quantity.append((name, low, high))
        key = (T,) + tuple((name, _value_key(low), _value_key(high)) for name, low, high in per_quantity)
        if key not in self._limit_tables:
            lows, highs = [], []
            for name, low, high in per_quantity:
                low = np.full(self.dofs, -np.inf) if low is None else _bounds_array(name, low, self.dofs)
                high = np.full(self.dofs, np.inf) if high is None else _bounds_array(name, high, self.dofs)
                if np.any(low > high):
                    raise ValueError(f"{name} limits have lower > upper: {low} > {high}")
                lows.append(low)
                highs.append(high)
            if len(self._limit_tables) >= self.max_plans:
                self._limit_tables.clear()
            repeats = [T, T, T, T - 1]
            self._limit_tables[key] = (np.repeat(np.array(lows), repeats, axis=0),
                                       np.repeat(np.array(highs), repeats, axis=0))
        return self._limit_tables[key]

    @staticmethod
    def _free_part(plan: Plan, p0: np.ndarray, v0: np.ndarray, row: int, dof: int) -> float:
        """The free motion's part of limit row ``row`` for ``dof``: ``p0 + t v0``, ``v0`` or 0 (see ``_bounds``)."""
        quantity, sample = plan.sample_of_row(row)
        if quantity == "position":
            return float(p0[dof] + plan.t[sample] * v0[dof])
        return float(v0[dof]) if quantity == "velocity" else 0.0

    def _check_fixed_rows(self, plan: Plan, rhs: np.ndarray, lo: np.ndarray, hi: np.ndarray, p0: np.ndarray,
                          v0: np.ndarray, sets: tuple[str, ...]) -> None:
        """Raise QPMPInfeasibleError, naming the DOF, quantity and sample, if a row the goal fixes breaks a limit."""
        fixed = plan.fixed
        values = fixed.coefficients @ rhs  # (F, D)
        broken = (values > hi[fixed.index] + self.tol) | (values < lo[fixed.index] - self.tol)
        if broken.any():
            row, dof = np.argwhere(broken)[0]
            index = int(fixed.index[row])
            quantity, sample = plan.sample_of_row(index)
            free = self._free_part(plan, p0, v0, index, int(dof))
            value, low, high = values[row, dof] + free, lo[index, dof] + free, hi[index, dof] + free
            raise QPMPInfeasibleError(int(dof), sets, f"the {quantity} at sample {sample} (t = {plan.t[sample]:.4g} s) "
                                      f"is fixed by the {fixed.source[row]} to {value:.6g}, outside the limits "
                                      f"[{low:.6g}, {high:.6g}]")

    def _solve_limited(self, plan: Plan, rhs: np.ndarray, weights: np.ndarray, values: np.ndarray, lo: np.ndarray,
                       hi: np.ndarray, sets: tuple[str, ...]) -> list[tuple[int, QPResult]]:
        """``(dof, result)`` for the DOFs whose equality-only solution ``weights`` (N, D), with row values
        ``values`` (4T-1, D), breaks a limit: solved by the lazy scheme, or with every row by PIQP."""
        qp = plan.limited_qp
        if self.lazy:  # the lazy scheme's first check finds the DOFs that break a limit
            dofs = np.arange(self.dofs)
            outcome = solve_lazy(qp, -plan.theta, rhs, lo, hi, weights, values, neighbourhood=self.neighbourhood,
                                 tol=self.tol)
        else:
            candidate = qp.candidate[:, None]
            dofs = np.flatnonzero(np.any(candidate & ((values > hi + self.tol) | (values < lo - self.tol)), axis=0))
            rows = qp.candidate
            outcome = solve_full(qp.hessian, -plan.theta[:, dofs], qp.equality, rhs[:, dofs], qp.rows[rows],
                                 lo[rows][:, dofs], hi[rows][:, dofs])
            outcome = [result if isinstance(result, InfeasibleQP)
                       else QPResult(result.x, np.flatnonzero(rows)[result.rows], result.rounds, result.method)
                       for result in outcome]
        results = []
        for dof, result in zip(dofs, outcome):
            if isinstance(result, InfeasibleQP):
                raise QPMPInfeasibleError(int(dof), sets, str(result))
            if result.rounds > 0:  # else the closed form met every limit
                results.append((int(dof), result))
        return results


def _value_key(value) -> tuple | None:
    """A hashable key equal for equal values (shape and float64 bytes), for the limit tables' cache."""
    if value is None:
        return None
    array = np.asarray(value, dtype=float)
    return array.shape, array.tobytes()


def _bounds_array(name: str, value, dofs: int) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    array = np.broadcast_to(array, (dofs,)) if array.ndim == 0 else array
    if array.shape != (dofs,) or np.any(np.isnan(array)):
        raise ValueError(f"{name} limit must be a scalar or an array of shape ({dofs},) without NaN, got {value}")
    return array
