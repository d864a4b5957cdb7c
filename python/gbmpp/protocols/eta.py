"""How many steps a loading has left, for its progress bar's total and ETA. A test stops at a
post-peak drop no one can predict before the peak, so the estimate changes kind: before the
peak it is the steps to max_strain at the steps per strain so far (an upper bound, shown as
one), after it the stress's recent fall extrapolated to the stop."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

FALL_WINDOW = 5  # samples the post-peak fall is measured over
Samples = Sequence[float] | np.ndarray  # one value per sample (a history column's values)


def steps_left(
    steps: Samples,
    strain: Samples,
    stress: Samples,
    *,
    stop_fraction: float,
    max_strain: float,
) -> tuple[int, bool] | None:
    """(steps left, is_bound) from a loading's history so far (steps from its start, axial
    strain, axial stress Pa; one value per sample), or None when no strain has accrued.

    After the peak (the last FALL_WINDOW + 1 samples all below it, the last lower than the
    first): the steps for the stress
    to fall from its last value to stop_fraction × peak at the mean fall per step of those
    samples, is_bound False. Otherwise the steps to max_strain at the mean steps per strain so
    far, is_bound True (the test ends there at the latest)."""
    if len(steps) < 2 or not strain[-1] > strain[0]:
        return None
    done = steps[-1] - steps[0]
    peak = float(np.max(stress))  # in C: Python's max would step through a numpy column
    k = len(stress) - 1 - FALL_WINDOW
    recent = stress[k:]
    # the whole window past the peak, and lower at its end than at its start
    falling = k > 0 and float(np.max(recent)) < peak and recent[-1] < recent[0]
    if falling:
        per_step = (recent[0] - recent[-1]) / (steps[-1] - steps[k])
        return max(0, round((recent[-1] - stop_fraction * peak) / per_step)), False
    per_strain = done / (strain[-1] - strain[0])
    return max(0, round((max_strain - strain[-1]) * per_strain)), True
