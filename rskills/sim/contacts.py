"""Calibrated ball contact parameters: one explicit ``<pair>`` per surface the ball can touch.

MuJoCo's default contacts do not bounce, and soft ones let a fast ball tunnel through the 1 cm paddle
(docs/reference-values.md §2). Every ball contact is therefore an explicit ``<pair>`` with the *direct* form of
``solref`` — ``(-stiffness, -damping)``, a mass-normalised spring–damper — and a flat impedance ``solimp``
(``d`` = 0.99 at any depth, so that restitution does not depend on penetration). The stiffness puts about 7.5
timesteps in a contact (ω·h ≈ 0.42, so that where in a step a contact begins changes its restitution by at most
±0.03); the damping was then tuned, at that timestep, for the restitution wanted. The table's contact is softer
(stiffness ÷ 3: ω·h ≈ 0.24, ≈ 13 steps in a contact), because the tracker predicts through its bounce: the
scatter of its normal restitution over contact phases falls from σ 0.011 to 0.003 (a 0.8 m drop over 20 phases)
at the same mean bounce; a ball at 4 m/s still stays ≥ 10 mm above the table top.

Calibrated by :func:`rskills.sim.calibration.calibrate_contacts` at ``TIMESTEP`` = 1/1800 s (checked by
``tests/sim/test_contacts.py``): each damping bisected for the mean over five contact phases (where in a step the
contact begins) — the ITTF bounce of 0.23 m, and a paddle restitution of 0.78 over 2, 5 and 8 m/s. (The same
procedure at 1/2400 s with stiffness 1e6 gives the previous dampings, 61.6 and 161.3.)

* table (stiffness 1.875e5, damping 26.86): a ball dropped from 0.30 m (ball bottom above the table top, from
  rest, in air) bounces to 0.230 m (mean over contact phases; before the softer table: 0.220–0.243 m over them).
* paddle (damping 121.7, arm held by PD): relative normal restitution 0.751–0.805 over 2–10 m/s and contact
  phases (0.766 / 0.802 / 0.771 / 0.779 at 2 / 5 / 8 / 10 m/s at the first phase; mean 0.780).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class PairParameters:
    """Parameters of one ball ``<pair>``.

    Attributes
    ----------
    stiffness : float
        Direct-form stiffness [1/s²] (``solref[0] = -stiffness``).
    damping : float
        Direct-form damping [1/s] (``solref[1] = -damping``).
    friction : tuple of 5 floats
        Sliding, sliding, torsional, rolling, rolling friction coefficients.
    condim : int
        Contact dimensionality (3: normal and sliding friction).
    """

    stiffness: float
    damping: float
    friction: tuple[float, float, float, float, float] = (0.25, 0.25, 0.005, 0.0, 0.0)
    condim: int = 3

    @property
    def solref(self) -> tuple[float, float]:
        """``(-stiffness, -damping)``: MuJoCo's direct ``solref``."""
        return (-self.stiffness, -self.damping)


SOLIMP = (0.99, 0.99, 0.001, 0.5, 2.0)
"""Flat impedance for every ball pair: ``d`` = 0.99 whatever the penetration."""

CONTACT_STIFFNESS = 5.625e5
"""Direct-form stiffness [1/s²] of the ball pairs but the table's (:data:`TABLE_STIFFNESS`): ω = √k = 750 rad/s, a
contact lasts ≈ π/ω ≈ 4.2 ms (≈ 7.5 steps of 1/1800 s) and a 10 m/s impact penetrates ≈ v/ω ≈ 13 mm, so the
ball's centre (radius 20 mm) stays ≥ 7 mm short of the 1 cm paddle's mid-plane."""

TABLE_STIFFNESS = CONTACT_STIFFNESS / 3
"""Direct-form stiffness [1/s²] of ball–table: ω = 433 rad/s, a contact lasts ≈ 7.3 ms (≈ 13 steps), so that its
restitution hardly depends on where in a step it begins (module docstring); 4 m/s penetrates ≈ 9 mm."""
TABLE_DAMPING = 26.86
"""Direct-form damping [1/s] of ball–table (calibrated: 0.30 m drop → 0.230 m bounce, mean over contact phases)."""
PADDLE_DAMPING = 121.7
"""Direct-form damping [1/s] of ball–paddle (calibrated: normal restitution 0.78 over 2–8 m/s and contact phases)."""

TABLE = PairParameters(TABLE_STIFFNESS, TABLE_DAMPING, friction=(0.25, 0.25, 0.005, 0.0, 0.0))
"""Ball–table pair (table-tennis table, friction 0.25)."""
NET = PairParameters(CONTACT_STIFFNESS, 450.0, friction=(0.3, 0.3, 0.005, 0.0, 0.0))
"""Ball–net pair: a heavily damped (dead) contact, a stand-in for the soft net. The uncalibrated pairs (net,
floor, arm) keep their damping per step (damping × timestep) from 1/2400 s, as the stiffness keeps ω·h."""
FLOOR = PairParameters(CONTACT_STIFFNESS, 112.5, friction=(0.4, 0.4, 0.005, 0.0, 0.0))
"""Ball–floor pair (not calibrated; the referee only needs the first floor contact)."""
PADDLE = PairParameters(CONTACT_STIFFNESS, PADDLE_DAMPING, friction=(0.5, 0.5, 0.005, 0.0, 0.0))
"""Ball–paddle pair (rubber: higher friction)."""
ARM = PairParameters(CONTACT_STIFFNESS, 225.0, friction=(0.3, 0.3, 0.005, 0.0, 0.0))
"""Ball–arm-link pairs (links and handle; not calibrated)."""
