"""The imitation study on the thesis's test demonstration (Figs. 3–8): DMP versus QPMP on one joint.

Topics written (``<v>`` is empty for the Savitzky–Golay-filtered demonstration and ``/raw`` for the raw one):

- ``/demo/truth``: the analytic demonstration; ``<v>/demo``: the demonstration the primitives learn from;
  ``<v>/demo/scaled``: it played over the new duration;
- ``<v>/qp/planned``: the QPMP trajectory; ``<v>/qp/executed``: the tracking controller (eq. 19) following it;
- ``<v>/dmp/executed``: the hitting DMP (eq. 14–15) rollout;
- ``/qp/basis``: the Gaussians, their weights and the weighted Gaussians (Fig. 3);
- ``<v>/claims``: the numbers that state the figure's claim; ``<v>/qp/outcome``: feasible or not.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from rskills.primitives import (
    QPMP,
    AccelerationStep,
    HittingDMP,
    Limits,
    QPMPInfeasibleError,
    Trajectory,
    ViaPoint,
    differentiate,
    reference_at,
    thesis_demonstration,
    time_scaled,
    track,
)

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class SmoothingSettings:
    """Savitzky–Golay smoothing of a demonstration: ``window`` samples (None: the raw positions differentiated) and
    the polynomial ``order``."""

    window: int | None = 201
    order: int = 5


@dataclass(frozen=True)
class QPMPSettings:
    """QPMP's Gaussians, the lazy-constraint scheme (with ``neighbourhood`` samples added beside a violated one), and
    the final fraction of the movement without acceleration limits (:class:`rskills.primitives.QPMP`)."""

    n_basis: int = 100
    lazy: bool = True
    neighbourhood: int = 0
    accel_off_fraction: float = 0.0


@dataclass(frozen=True)
class DMPSettings:
    """The hitting DMP's Gaussians and gains (:class:`rskills.primitives.HittingDMP`)."""

    n_basis: int = 100
    alpha_y: float = 15.0
    alpha_z: float = 4.0


@dataclass(frozen=True)
class ControllerSettings:
    """The tracking controller's gain ``alpha`` [1/s] (eq. 19; ``beta = alpha / 4``)."""

    alpha: float = 15.0


@dataclass(frozen=True)
class PrimitiveSettings:
    """The primitives' parameters (the ``primitive`` config group): step [s], smoothing, QPMP, DMP, controller."""

    dt: float = 0.001
    smoothing: SmoothingSettings = field(default_factory=SmoothingSettings)
    qpmp: QPMPSettings = field(default_factory=QPMPSettings)
    dmp: DMPSettings = field(default_factory=DMPSettings)
    controller: ControllerSettings = field(default_factory=ControllerSettings)


@dataclass(frozen=True)
class ImitationStudy:
    """One imitation experiment: a new start ``(p0, v0)`` and goal ``(pf, vf)`` at ``tf`` [s] (None: the
    demonstration's own), optional via point, position limit, sensor noise and disturbance (Figs. 3–8)."""

    primitive: PrimitiveSettings
    name: str = "imitation"
    demo_noise: float = 0.0
    compare_raw: bool = False
    n_basis: int | None = None
    p0: float | None = None
    v0: float | None = None
    pf: float | None = None
    vf: float | None = None
    tf: float = 1.0
    t_end: float | None = None
    position_limit: float | None = None
    via: ViaPoint | None = None
    sensor_noise: float = 0.0
    disturbance: AccelerationStep | None = None

    def run(self, rec, rng: np.random.Generator, progress=None) -> None:
        """Plan, execute and roll out every variant of the demonstration; write to ``rec`` (module docstring)."""
        prim = self.primitive
        truth = thesis_demonstration(prim.dt)
        record(rec, "/demo/truth", truth, "demo", "analytic demo")
        positions = truth.q + rng.normal(0.0, self.demo_noise, truth.q.shape) if self.demo_noise else truth.q
        variants = {"": differentiate(truth.t, positions, prim.smoothing.window, prim.smoothing.order)}
        if self.compare_raw:
            variants["/raw"] = differentiate(truth.t, positions, window=None)
        items = variants.items() if progress is None else progress(variants.items(), len(variants))
        for prefix, demo in items:
            self.variant(rec, rng, prefix, demo, truth)

    def variant(self, rec, rng: np.random.Generator, prefix: str, demo: Trajectory, truth: Trajectory) -> None:
        """One variant: QPMP, the tracking controller, the hitting DMP, the claims."""
        prim = self.primitive
        name = "raw" if prefix else "filtered"
        p0 = demo.q[0, 0] if self.p0 is None else self.p0
        v0 = demo.qd[0, 0] if self.v0 is None else self.v0
        pf = demo.q[-1, 0] if self.pf is None else self.pf
        vf = demo.qd[-1, 0] if self.vf is None else self.vf
        record(rec, f"{prefix}/demo", demo, "demo", f"{name} demo")
        record(rec, f"{prefix}/demo/scaled", time_scaled(demo, self.tf), "reference", "scaled demo")
        qpmp = QPMP(demo, n_basis=self.n_basis or prim.qpmp.n_basis, dt=prim.dt, lazy=prim.qpmp.lazy,
                    neighbourhood=prim.qpmp.neighbourhood, accel_off_fraction=prim.qpmp.accel_off_fraction)
        limits = Limits.symmetric(position=self.position_limit) if self.position_limit is not None else None
        via = () if self.via is None else (self.via,)
        try:
            solution = qpmp.generate(p0, v0, pf, vf, self.tf, via=via, limits=limits)
        except QPMPInfeasibleError as error:  # an outcome to record, not a crash
            log.warning("%s: %s", self.name, error)
            rec.metrics(f"{prefix}/qp/outcome", feasible=False, dof=error.dof)
            return
        rec.metrics(f"{prefix}/qp/outcome", feasible=True, lazy_rounds=solution.rounds[0],
                    lazy_rows=len(solution.rows[0]))
        planned = solution.trajectory
        record(rec, f"{prefix}/qp/planned", planned, "planned", "QP")
        t_end = self.t_end or self.tf
        executed = track(planned, alpha=prim.controller.alpha, dt=prim.dt, t_end=t_end, noise=self.sensor_noise,
                         disturbance=self.disturbance, rng=rng)
        record(rec, f"{prefix}/qp/executed", executed, "executed", "QP")
        dmp = HittingDMP(prim.dmp.n_basis, prim.dmp.alpha_y, alpha_z=prim.dmp.alpha_z).fit(demo)
        dmp_run = dmp.rollout(p0, v0, pf, vf, self.tf, dt=prim.dt, t_end=t_end)
        record(rec, f"{prefix}/dmp/executed", dmp_run, "executed", "DMP")
        if prefix == "":
            t = planned.t
            gaussians = solution.basis(t)
            rec.arrays("/qp/basis", t=t, gaussians=gaussians, weights=solution.weights[:, 0],
                       weighted=gaussians * solution.weights[:, 0], centres=solution.basis.centres)
        claims = self.claims(planned, executed, dmp_run, pf, vf, truth)
        if self.position_limit is not None:
            claims["position_limit"] = self.position_limit
        rec.metrics(f"{prefix}/claims", **claims)
        log.info("%s %s: %s", self.name, name, ", ".join(f"{k}={v:.3g}" for k, v in claims.items()))

    def claims(self, planned: Trajectory, executed: Trajectory, dmp: Trajectory, pf: float, vf: float,
               truth: Trajectory) -> dict[str, float]:
        """The numbers each figure's claim rests on (asserted by the tests)."""
        claims = {
            "qp_final_position_error": abs(planned.q[-1, 0] - pf),
            "qp_final_velocity_error": abs(planned.qd[-1, 0] - vf),
            "executed_final_position_error": abs(executed.q[-1, 0] - reference_at(planned, executed.t[-1:])[0][0, 0]),
            "dmp_final_position_error": abs(dmp.q[-1, 0] - reference_at(planned, dmp.t[-1:])[0][0, 0]),
            "dmp_final_velocity_error": abs(dmp.qd[-1, 0] - vf),
            "qp_max_abs_position": float(np.abs(planned.q).max()),
            "dmp_max_abs_position": float(np.abs(dmp.q).max()),
        }
        if self.via is not None:
            k = int(np.argmin(np.abs(planned.t - self.via.time)))
            if self.via.position is not None:
                claims["via_position_error"] = abs(planned.q[k, 0] - self.via.position)
            if self.via.velocity is not None:
                claims["via_velocity_error"] = abs(planned.qd[k, 0] - self.via.velocity)
        if self.disturbance is not None:
            error = np.abs(executed.q[:, 0] - reference_at(planned, executed.t)[0][:, 0])
            claims["disturbance_peak_error"] = float(error.max())
            claims["recovery_error_at_tf"] = float(error[np.argmin(np.abs(executed.t - self.tf))])
        target = time_scaled(truth, self.tf)  # the analytic demo over the new duration
        for label, trajectory in (("qp", planned), ("dmp", dmp)):
            acceleration = reference_at(trajectory, target.t)[2]
            claims[f"{label}_rms_acceleration_error_vs_truth"] = float(
                np.sqrt(np.mean((acceleration - target.qdd) ** 2)))
        return claims


def record(rec, topic: str, trajectory: Trajectory, kind: str, label: str) -> None:
    """Write ``trajectory`` to ``rec`` under ``topic``."""
    rec.trajectory(topic, trajectory.t, trajectory.q, trajectory.qd, trajectory.qdd, kind=kind, label=label)
