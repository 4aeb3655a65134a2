"""walkcompass.Estimator: numpy blocks in, the same events as run()."""
import numpy as np
import pandas as pd
import pytest

import walkcompass
from conftest import PALM, SAMPLE

SITE = {"lat": 45.218, "lon": 5.807, "alt_km": 0.2, "date": 2016.42}


@pytest.mark.parametrize("path", [SAMPLE, PALM], ids=["sample", "palm"])
@pytest.mark.parametrize("block_s", [0.37, 5.0, 1e9])
def test_blocks_give_the_events_of_run(path, block_s):
    rec = walkcompass.read(path)
    expected = walkcompass.run(rec, north="robust", **SITE)
    est = walkcompass.Estimator(north="robust", **SITE)
    end = max(s.t[-1] for s in (rec.accelerometer, rec.gyroscope, rec.magnetometer))
    frames = []
    start = 0.0
    while start <= end:
        stop = start + block_s
        blocks = {}
        for name in ("accelerometer", "gyroscope", "magnetometer"):
            s = getattr(rec, name)
            k = (s.t >= start) & (s.t < stop)
            blocks[name] = (s.t[k], s.xyz[k])
        est.push(**blocks)
        frames.append(est.poll_frame())
        start = stop
    est.finish()
    frames.append(est.poll_frame())
    got = pd.concat(frames, ignore_index=True)
    assert len(got) == len(expected) > 50
    pd.testing.assert_frame_equal(got, expected, check_dtype=False)
    assert est.rejected_samples == 0


def test_poll_dicts_and_n_by_4_arrays():
    rec = walkcompass.read(SAMPLE)
    est = walkcompass.Estimator(placement="pocket")
    est.push(np.column_stack([rec.accelerometer.t, rec.accelerometer.xyz]),
             np.column_stack([rec.gyroscope.t, rec.gyroscope.xyz]))
    est.finish()
    events = est.poll()
    assert len(events) > 50 and set(events[0]) == set(walkcompass.STEP_COLUMNS)
    assert all(e["placement"] == "pocket" for e in events)
    assert all(np.isnan(e["heading_deg"]) for e in events)  # no magnetometer: no heading
    assert est.poll() == []


def test_bad_block_shape():
    est = walkcompass.Estimator()
    with pytest.raises(ValueError):
        est.push(accelerometer=(np.arange(3.0), np.zeros((2, 3))))
