"""Issue 12: a run says how much of its inputs the recording lost (gaps in the header stamps),
as the mission runner and the demo summary print it."""

from __future__ import annotations

import numpy as np
import pytest

from oei_advisor.bag.completeness import completeness, stamp_gaps


def test_no_gaps_in_a_regular_series() -> None:
    t = 1000.0 + 0.02 * np.arange(5000)
    assert stamp_gaps(t)[:2] == (0, 0.0)


def test_gaps_are_counted_and_timed() -> None:
    t = list(1000.0 + 0.02 * np.arange(1000))
    del t[100:150]          # 1.0 s missing
    del t[500:510]          # 0.2 s missing
    gaps, missing, period = stamp_gaps(np.array(t))
    assert gaps == 2
    assert period == pytest.approx(0.02)
    assert missing == pytest.approx(1.2, abs=1e-6)


def test_completeness_describes_loss(tmp_path) -> None:
    t = np.concatenate([np.arange(0, 10, 0.02), np.arange(14, 20, 0.02)])
    c = completeness(tmp_path, "/air_data", t)
    assert not c.complete and c.gaps == 1
    assert "4.0 s of 20 s missing" in c.describe()
    assert c.recorder_lost == -1                          # no metadata.yaml here
