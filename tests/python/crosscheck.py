"""The FMI cross-check band rule, as the FMI community compares a result with a reference
(fmi-cross-check): the reference resampled to 1000 points over its time span; a band of
+-21 samples in time and +-10 % of the reference's range in value (+-10 % of |value| for a
constant, +-0.5 for a constant zero); a variable fails when more than 10 % of the result's
samples, resampled to the same points, fall outside the band."""

from __future__ import annotations

import numpy as np

SAMPLES = 1000
WINDOW = 21
VALUE_FRACTION = 0.1
OUTSIDE_LIMIT = 0.1


def band(t_ref: np.ndarray, y_ref: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The resampling points and the lower and upper edges of the band around the reference."""
    t = np.linspace(t_ref[0], t_ref[-1], SAMPLES)
    y = np.interp(t, t_ref, y_ref)
    span = float(np.max(y) - np.min(y))
    if span == 0.0:
        margin = VALUE_FRACTION * abs(float(y[0])) if y[0] != 0.0 else 0.5
    else:
        margin = VALUE_FRACTION * span
    lower = np.empty_like(y)
    upper = np.empty_like(y)
    for i in range(SAMPLES):
        window = y[max(0, i - WINDOW) : i + WINDOW + 1]
        lower[i] = np.min(window) - margin
        upper[i] = np.max(window) + margin
    return t, lower, upper


def outside_fraction(t_ref, y_ref, t, y) -> float:
    """The fraction of the result's resampled points outside the reference's band."""
    points, lower, upper = band(np.asarray(t_ref, float), np.asarray(y_ref, float))
    value = np.interp(points, np.asarray(t, float), np.asarray(y, float))
    return float(np.mean((value < lower) | (value > upper)))


def passes(t_ref, y_ref, t, y) -> bool:
    """Whether the result passes the cross-check band rule against the reference."""
    return outside_fraction(t_ref, y_ref, t, y) <= OUTSIDE_LIMIT
