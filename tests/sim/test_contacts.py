"""Calibrated contacts: ITTF drop bounce and paddle restitution (docs/reference-values.md §2)."""

import numpy as np
import pytest

from rskills.sim import TIMESTEP, drop_bounce_height, paddle_restitution
from rskills.sim.calibration import drop_bounce_mean, paddle_restitution_mean


def test_drop_from_30_cm_bounces_to_23_cm(sim):
    assert drop_bounce_height(sim, 0.30) == pytest.approx(0.23, abs=0.02)


def test_drop_bounce_whatever_the_contact_phase(sim):
    heights = [drop_bounce_height(sim, 0.30 + dz) for dz in np.linspace(0, 0.0025, 6)]
    assert np.all(np.abs(np.array(heights) - 0.23) <= 0.02), heights


def test_the_tables_restitution_hardly_depends_on_where_in_a_step_the_contact_begins(sim):
    """The softer table contact (contacts.TABLE_STIFFNESS): a 0.8 m drop's restitution over 10 contact phases.
    Measured σ 0.003; the stiffer contact before it gave 0.011, most of the tracker's error across a bounce."""
    drop, v = 0.8, np.sqrt(2 * 9.81 * 0.8)
    e = [np.sqrt(drop_bounce_height(sim, drop + v * TIMESTEP * f) / drop) for f in np.arange(10) / 10]
    assert np.std(e) < 0.006, e


@pytest.mark.parametrize("speed", [2.0, 5.0, 8.0])
def test_paddle_restitution(sim, speed):
    assert paddle_restitution(sim, speed) == pytest.approx(0.78, abs=0.05)
    # the same across where in a timestep the contact begins
    phases = [paddle_restitution(sim, speed, gap=0.001 + speed * TIMESTEP * f) for f in np.linspace(0, 0.9, 4)]
    assert np.all(np.abs(np.array(phases) - 0.78) <= 0.05), phases
    assert not sim.warnings()


def test_bad_speed(sim):
    with pytest.raises(ValueError, match="speed"):
        paddle_restitution(sim, 0.0)


def test_contacts_are_calibrated_at_this_timestep(sim):
    """The dampings in contacts.py are what calibrate_contacts gives at the world's timestep and stiffness: the
    phase-averaged targets are met (measured: off by 4e-5 and 3e-5); a damping off by 1 [1/s] would miss them by
    ≈ 9e-4 and 1.5e-3."""
    assert drop_bounce_mean(sim) == pytest.approx(0.23, abs=5e-4)
    assert paddle_restitution_mean(sim) == pytest.approx(0.78, abs=8e-4)
