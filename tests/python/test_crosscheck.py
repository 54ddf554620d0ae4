"""The cross-check band helper itself: it passes a result on its reference and small
deviations, and fails a clearly different one."""

import numpy as np

from crosscheck import outside_fraction, passes


def test_the_band_accepts_small_deviations_and_rejects_wrong_results() -> None:
    t = np.linspace(0.0, 10.0, 501)
    y = np.sin(t)
    assert passes(t, y, t, y)
    assert passes(t, y, t + 0.02, np.sin(t) + 0.05), "a small shift and offset stay in the band"
    assert not passes(t, y, t, np.cos(t)), "a different signal leaves the band"
    assert not passes(t, y, t, y + 0.5), "an offset of a quarter of the range leaves the band"
    assert passes(t, np.zeros_like(t), t, np.full_like(t, 0.4)), "zero reference: +-0.5"
    assert not passes(t, np.full_like(t, 2.0), t, np.full_like(t, 2.3)), "constant: +-10 %"
    assert 0.0 < outside_fraction(t, y, t, np.where(t > 8.0, 5.0, y)) < 0.3
