"""What a QPMP needs for one duration: the basis at the samples, the equality rows and their KKT solution, the
limit rows and which of them the equality rows fix (eq. 16–17, 22, 25–26). Built once per duration and cached.

Limit rows (eq. 25–26) act on the weights w and come in four consecutive groups of one row per sample:
position ``ψ″(t_k)``, velocity ``ψ′(t_k)``, acceleration ``ψ(t_k)`` and jerk ``(ψ(t_k) - ψ(t_{k-1})) / Δt``, so
``4T - 1`` rows, each bounded on both sides.

Fixed rows. Some limit rows are known, by construction, to be linear combinations of the equality rows, so that
their value is set by the goal alone: the position and velocity at t = 0 (``ψ′(0) = ψ″(0) = 0``), the end state at
t_f, a via-point on a sample, and, with the acceleration switched off after ``t_c``, every sample after the cut
(acceleration and jerk 0, velocity that of t_f, position that of t_f minus ``(t_f - t) v_f``). They are listed with
their coefficients when the plan is built, checked against the limits directly, and never enter a working set:
no decision about them hangs on a computed number being zero.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.linalg import lu_factor, lu_solve

from rskills.primitives.basis import GaussianBasis
from rskills.primitives.lazy_qp import LimitedQP

QUANTITIES = ("position", "velocity", "acceleration", "jerk")

VIA_ON_SAMPLE = 1e-9
"""A via-point within this fraction of a sample step of a sample is on that sample [-]."""


@dataclass(frozen=True)
class FixedRows:
    """Limit rows fixed by the equality rows: ``limit_rows[index] @ w = coefficients @ (E w)``.

    Attributes
    ----------
    index : ndarray of int, shape (F,)
        Which limit rows.
    coefficients : ndarray, shape (F, m)
        Their combination of the equality rows.
    source : tuple of str, length F
        What fixes each: ``"start"``, ``"end"`` or ``"via-point"``.
    """

    index: np.ndarray
    coefficients: np.ndarray
    source: tuple[str, ...]


@dataclass
class Plan:
    """The cached matrices of one duration and one set of equality rows.

    Attributes
    ----------
    basis : GaussianBasis
        The Gaussians over ``[0, t_c]`` [s].
    t : ndarray, shape (T,)
        Sample times [s].
    gaussians, integrals, double_integrals : ndarray, shape (T, N) each
        ``ψ(t_k)``, ``ψ′(t_k)``, ``ψ″(t_k)``: the weights' map to acceleration, velocity and position (eq. 16–17).
    hessian : ndarray, shape (N, N)
        The Gram matrix Ψ of eq. 21 in normalised time.
    equality : ndarray, shape (m, N)
        Rows of eq. 22: end position, end velocity, then the via-points' rows.
    equality_times : ndarray, shape (m,)
        Time of each equality row [s].
    equality_is_position : ndarray of bool, shape (m,)
        Whether each equality row fixes a position (else a velocity).
    theta : ndarray, shape (N, D)
        The θ term of the cost for this duration, ``(T_d/t_f)² θ`` (eq. 18, 20): the cost is ``½ wᵀΨw - θᵀw``.
    free : ndarray, shape (N, D)
        Equality-only minimiser for zero right-hand sides (the θ term of eq. 20).
    response : ndarray, shape (N, m)
        Change of the equality-only minimiser per unit right-hand side.
    motion_free : ndarray, shape (3, T, D)
        Position, velocity and acceleration of ``free``.
    motion_response : ndarray, shape (3T, m)
        The same per unit right-hand side, stacked.
    fixed : FixedRows
        Limit rows that the equality rows fix.
    """

    basis: GaussianBasis
    t: np.ndarray
    gaussians: np.ndarray
    integrals: np.ndarray
    double_integrals: np.ndarray
    hessian: np.ndarray
    equality: np.ndarray
    equality_times: np.ndarray
    equality_is_position: np.ndarray
    theta: np.ndarray
    free: np.ndarray
    response: np.ndarray
    motion_free: np.ndarray
    motion_response: np.ndarray
    fixed: FixedRows

    @cached_property
    def motion_rows(self) -> np.ndarray:
        """``[ψ″; ψ′; ψ]`` at the samples, (3, T, N): weights to position, velocity, acceleration."""
        return np.stack([self.double_integrals, self.integrals, self.gaussians])

    @cached_property
    def limit_rows(self) -> np.ndarray:
        """The rows of eq. 25–26 for ``w``, shape (4T-1, N) (see the module docstring)."""
        jerk = np.diff(self.gaussians, axis=0) / np.diff(self.t)[:, None]
        return np.concatenate([self.double_integrals, self.integrals, self.gaussians, jerk])

    @cached_property
    def limit_groups(self) -> np.ndarray:
        """Which quantity each limit row bounds, shape (4T-1,): 0 position … 3 jerk."""
        return np.repeat(np.arange(4), [self.t.size] * 3 + [self.t.size - 1])

    @cached_property
    def limited_qp(self) -> LimitedQP:
        """The limited QP's shared part, with the fixed rows kept out of its working sets."""
        candidate = np.ones(self.limit_groups.size, dtype=bool)
        candidate[self.fixed.index] = False
        return LimitedQP(self.hessian, self.equality, self.limit_rows, self.limit_groups, candidate,
                         self.likely_active_rows & candidate, differenced=self.t.size - 1, steps=np.diff(self.t))

    @cached_property
    def likely_active_rows(self) -> np.ndarray:
        """The acceleration rows at the samples nearest the Gaussians' centres, as a mask of shape (4T-1,).

        Where the acceleration saturates, the sum of Gaussians touches its bound once per Gaussian, near its centre
        (on the bench's hard case, 89 % of the acceleration samples at their bound are the samples nearest a
        centre). The lazy scheme starts DAQP with these rows active when they are violated, which halves DAQP's
        iterations there; it is a guess that the solver corrects, not a constraint.
        """
        T = self.t.size
        nearest = np.clip(np.rint(self.basis.centres / (self.t[1] - self.t[0])).astype(int), 0, T - 1)
        mask = np.zeros(self.limit_groups.size, dtype=bool)
        mask[2 * T + nearest] = True
        return mask

    def row_values(self, motion: np.ndarray) -> np.ndarray:
        """``limit_rows @ w`` from the motion ``motion_rows @ w`` (3, T, D), without the product with the rows."""
        jerk = np.diff(motion[2], axis=0) / np.diff(self.t)[:, None]
        return np.concatenate([motion[0], motion[1], motion[2], jerk])

    def sample_of_row(self, row: int) -> tuple[str, int]:
        """The quantity and the sample index of limit row ``row`` (a jerk row's sample is its later one)."""
        T = self.t.size
        group = min(row // T, 3)
        return QUANTITIES[group], row - group * T + (group == 3)


def basis_integrals(basis: GaussianBasis, t: np.ndarray, t_cut: float):
    """ψ, ψ′, ψ″ at ``t`` [s] for a basis switched off after ``t_cut`` (eq. 16–17), shape (len(t), N) each."""
    inside = t <= t_cut
    gaussians = np.where(inside[:, None], basis(t), 0.0)
    t_in = np.minimum(t, t_cut)
    integrals = basis.integral(t_in, 0.0)
    double_integrals = basis.double_integral(t_in, 0.0) + (t - t_in)[:, None] * integrals
    return gaussians, integrals, double_integrals


def sample_times(tf: float, dt: float, via_times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``linspace(0, tf, round(tf/dt) + 1)``, with a sample within ``VIA_ON_SAMPLE`` steps of a via time moved onto it.

    Returns the times (T,) and, per via time, the index of its sample, or -1 when it falls between samples.
    """
    n = max(int(round(tf / dt)), 1) + 1
    t = np.linspace(0.0, tf, n)
    step = tf / (n - 1)
    samples = np.full(len(via_times), -1)
    for i, time in enumerate(via_times):
        k = int(np.argmin(np.abs(t - time)))
        if abs(t[k] - time) <= VIA_ON_SAMPLE * step:
            t[k], samples[i] = time, k
    return t, samples


def fixed_rows(t: np.ndarray, t_cut: float, equality_is_position: np.ndarray, via_samples: np.ndarray) -> FixedRows:
    """The limit rows that equality rows 0 (position at t_f), 1 (velocity at t_f) and the via rows fix.

    Known from the times alone (see the module docstring); ``via_samples`` gives the sample of each via row (equality
    rows 2…), -1 for none. Row layout as ``Plan.limit_rows``.
    """
    T, m = t.size, equality_is_position.size
    position, velocity, acceleration, jerk = 0, T, 2 * T, 3 * T - 1  # jerk row k - 1 + 3T is sample k's
    end_position, end_velocity = np.eye(m)[0], np.eye(m)[1]
    index: list[int] = [position, velocity]
    coefficients: list[np.ndarray] = [np.zeros(m), np.zeros(m)]  # ψ″(0) = ψ′(0) = 0
    source = ["start", "start"]
    for k in np.flatnonzero(t >= t_cut):  # on or after the cut: the end state, held
        index += [position + k, velocity + k]
        coefficients += [end_position - (t[-1] - t[k]) * end_velocity, end_velocity]
        source += ["end", "end"]
        if t[k] > t_cut:
            index.append(acceleration + k)
            coefficients.append(np.zeros(m))
            source.append("end")
            if k >= 1 and t[k - 1] > t_cut:
                index.append(jerk + k)
                coefficients.append(np.zeros(m))
                source.append("end")
    for row, k in zip(range(2, m), via_samples):  # via-points on a sample before the cut (after it: dependent)
        if k >= 0:
            index.append((position if equality_is_position[row] else velocity) + int(k))
            coefficients.append(np.eye(m)[row])
            source.append("via-point")
    index_array = np.array(index, dtype=int)
    first = np.unique(index_array, return_index=True)[1]
    return FixedRows(index_array[first], np.array(coefficients)[first], tuple(source[i] for i in first))


def check_duration(tf: float) -> None:
    """Raise ValueError unless the duration ``tf`` [s] is positive and finite."""
    if not (np.isfinite(tf) and tf > 0):
        raise ValueError(f"the final time tf must be positive and finite, got {tf}")


def build_plan(unit_basis: GaussianBasis, unit_hessian: np.ndarray, cut: float, theta: np.ndarray,
               demo_duration: float, tf: float, dt: float,
               via_times: tuple[tuple[float, bool, bool], ...] = ()) -> Plan:
    """The plan for duration ``tf`` [s] and via-point rows ``(time, has_position, has_velocity)``.

    Parameters
    ----------
    unit_basis, unit_hessian : GaussianBasis and ndarray, shape (N, N)
        The basis over ``[0, cut]`` in normalised time and its Gram matrix.
    cut : float
        Fraction of the movement after which the acceleration is switched off (1: never).
    theta : ndarray, shape (N, D)
        The demonstration's invariant θ (eq. 20, in normalised time).
    demo_duration, tf, dt : float
        The demonstration's duration T_d, the new duration and the sample step [s].

    Raises
    ------
    ValueError
        If ``tf`` is not positive and finite, a via-point is outside ``(0, tf)``, or the equality rows are
        linearly dependent.
    """
    check_duration(tf)
    # Eq. 18 in normalised time: the target acceleration d̈(t T_d/t_f) (T_d/t_f)² scales θ by (T_d/t_f)².
    theta = (demo_duration / tf) ** 2 * theta
    basis = GaussianBasis(unit_basis.centres * tf, unit_basis.widths / tf**2)
    t_cut = cut * tf
    rows = [(tf, True), (tf, False)]
    for time, has_position, has_velocity in via_times:
        if not 0.0 < time < tf:
            raise ValueError(f"via-point time {time} s is outside the movement (0, {tf}) s")
        rows += [(time, True)] * has_position + [(time, False)] * has_velocity
    times = np.array([r[0] for r in rows])
    is_position = np.array([r[1] for r in rows])
    t, via_samples = sample_times(tf, dt, times[2:])
    gaussians, integrals, double_integrals = basis_integrals(basis, t, t_cut)
    integrals[0] = double_integrals[0] = 0.0  # exact: integrals from 0 to 0
    _, row_integrals, row_double_integrals = basis_integrals(basis, times, t_cut)
    equality = np.where(is_position[:, None], row_double_integrals, row_integrals)
    m = len(rows)
    if np.linalg.matrix_rank(equality) < m:
        raise ValueError(f"the equality rows at times {times.tolist()} are linearly dependent "
                         "(two via-points at the same time, or a via-point velocity after the cut?)")
    n_basis, dofs = theta.shape
    kkt = lu_factor(np.block([[unit_hessian, equality.T], [equality, np.zeros((m, m))]]))
    rhs = np.zeros((n_basis + m, dofs + m))
    rhs[:n_basis, :dofs] = theta
    rhs[n_basis:, dofs:] = np.eye(m)
    solution = lu_solve(kkt, rhs)[:n_basis]
    free, response = solution[:, :dofs], solution[:, dofs:]
    motion_rows = np.stack([double_integrals, integrals, gaussians])
    return Plan(basis, t, gaussians, integrals, double_integrals, unit_hessian, equality, times, is_position,
                theta, free, response, motion_rows @ free, (motion_rows @ response).reshape(-1, m),
                fixed_rows(t, t_cut, is_position, via_samples))
