"""walkcompass.run against the walkcompass command's CSV, and read() of every format."""
import csv
import io
import math

import numpy as np
import pytest

import walkcompass
from conftest import DATA, PALM, SAMPLE

# Decimals of each number column of the CSV (io::write_step_row).
DECIMALS = {"t": 4, "local_x": 5, "local_y": 5, "local_z": 5, "heading_deg": 3,
            "heading_sigma_deg": 3, "compass_heading_deg": 3, "north_x": 5, "north_y": 5,
            "north_z": 5, "step_period": 4, "impact": 4, "local_sigma_deg": 2}


def assert_matches_csv(df, text, min_rows=50):
    rows = list(csv.reader(io.StringIO(text)))
    assert tuple(rows[0]) == walkcompass.STEP_COLUMNS
    assert list(df.columns) == rows[0]
    assert len(df) == len(rows) - 1 >= min_rows
    for i, row in enumerate(rows[1:]):
        for name, field in zip(rows[0], row):
            v = df[name].iloc[i]
            if name in DECIMALS:
                got = "" if math.isnan(v) else f"{v:.{DECIMALS[name]}f}"
            else:
                got = str(v)
            assert got == field, f"row {i} {name}: {got!r} != CLI {field!r}"


@pytest.mark.parametrize("path", [SAMPLE, PALM], ids=["sample", "palm"])
@pytest.mark.parametrize("settings,args", [
    ({}, []),
    ({"north": "imt"}, ["--north", "imt"]),
    ({"smooth": True, "placement": "meta"}, ["--smooth", "--placement", "meta"]),
    ({"method": "paper", "palm_axis_prior": 0.5, "lat": 48.2, "lon": 16.4, "date": "2025-06-01"},
     ["--method", "paper", "--palm-axis-prior", "0.5", "--lat", "48.2", "--lon", "16.4",
      "--date", "2025-06-01"]),
], ids=["default", "imt", "smooth", "site"])
def test_run_equals_cli(cli, path, settings, args):
    assert_matches_csv(walkcompass.run(path, **settings), cli("run", path, *args))


@pytest.mark.parametrize("path", sorted(str(p) for p in walkcompass.find_recordings(DATA / "formats")))
def test_run_formats_equal_cli(cli, path):
    # The bundled format samples are a few seconds long: a step or none.
    assert_matches_csv(walkcompass.run(path), cli("run", path), min_rows=0)


def test_run_recording_equals_run_path():
    rec = walkcompass.read(SAMPLE)
    a, b = walkcompass.run(rec, north="fusion"), walkcompass.run(SAMPLE, north="fusion")
    assert len(a) > 50
    assert a.equals(b)


def test_read_sample_units_and_summary():
    rec = walkcompass.read(SAMPLE)
    assert rec.format == "walkcompass"
    for s in (rec.accelerometer, rec.gyroscope, rec.magnetometer):
        assert s.t.ndim == 1 and s.xyz.shape == (len(s.t), 3) and len(s.t) > 1000
        assert np.all(np.diff(s.t) > 0)
    # m/s^2 with gravity; uT (the Earth's field is 25..65 uT)
    assert 9.0 < np.median(np.linalg.norm(rec.accelerometer.xyz, axis=1)) < 10.6
    assert 25 < np.median(np.linalg.norm(rec.magnetometer.xyz, axis=1)) < 65
    assert rec.meta["placement"] == "pocket" and rec.meta["lat_deg"] == pytest.approx(45.218)
    assert rec.truth is not None and {"t", "walk_heading_deg", "valid"} <= set(rec.truth.columns)
    streams = rec.summary["streams"].set_index("name")
    assert streams.loc["accelerometer", "used"] == len(rec.accelerometer.t)
    assert (streams["read"] == streams["used"] + streams["rejected"]).all()


def write_csv(path, header, rows, quote_header=False):
    with open(path, "w", newline="", encoding="utf-8") as f:
        csv.writer(f, quoting=csv.QUOTE_ALL if quote_header else csv.QUOTE_MINIMAL).writerow(header)
        csv.writer(f).writerows(rows)


def test_read_phyphox_sensor_logger_and_csv_give_the_same_samples(tmp_path):
    rec = walkcompass.read(SAMPLE)
    acc, gyr, mag = rec.accelerometer, rec.gyroscope, rec.magnetometer
    # phyphox export folder (Android frame, s, m/s^2, rad/s, uT)
    ph = tmp_path / "phyphox"
    ph.mkdir()
    for name, quantity, unit, s in (("Accelerometer", "Acceleration", "m/s^2", acc),
                                    ("Gyroscope", "Gyroscope", "rad/s", gyr),
                                    ("Magnetometer", "Magnetic field", "µT", mag)):
        write_csv(ph / f"{name}.csv", ["Time (s)"] + [f"{quantity} {a} ({unit})" for a in "xyz"],
                  [[repr(t), *map(repr, v)] for t, v in zip(s.t, s.xyz)], quote_header=True)
    # Sensor Logger (Android): ns since the epoch, columns z, y, x
    sl = tmp_path / "sensor-logger"
    sl.mkdir()
    t0 = 1_700_000_000_000_000_000
    for name, s in (("TotalAcceleration", acc), ("Gyroscope", gyr), ("Magnetometer", mag)):
        write_csv(sl / f"{name}.csv", ["time", "seconds_elapsed", "z", "y", "x"],
                  [[t0 + round(t * 1e9), repr(t), repr(v[2]), repr(v[1]), repr(v[0])]
                   for t, v in zip(s.t, s.xyz)])
    # generic CSV: accelerometer in g, time in ms, one file
    gen = tmp_path / "phone.csv"
    write_csv(gen, ["time_ms", "ax_g", "ay_g", "az_g"],
              [[repr(t * 1000), *(repr(c / 9.80665) for c in v)] for t, v in zip(acc.t, acc.xyz)])
    for path, fmt, sensors in ((ph, "phyphox", 3), (sl, "sensor-logger", 3), (gen, "csv", 1)):
        kw = {"columns": "t=time_ms:ms,ax=ax_g:g,ay=ay_g,az=az_g"} if fmt == "csv" else {}
        got = walkcompass.read(path, **kw)
        assert got.format == fmt
        for mine, ref in list(zip((got.accelerometer, got.gyroscope, got.magnetometer),
                                  (acc, gyr, mag)))[:sensors]:
            assert len(mine.t) == len(ref.t)
            # the clock starts at the first sample; values through the text round trip
            np.testing.assert_allclose(mine.t - mine.t[0], ref.t - ref.t[0], atol=1e-6)
            np.testing.assert_allclose(mine.xyz, ref.xyz, rtol=1e-9, atol=1e-9)
        if sensors == 1:
            assert len(got.gyroscope.t) == 0 and len(got.magnetometer.t) == 0
    # the same estimator output as the native trace (the clocks agree: the first sample is 0)
    base = walkcompass.run(SAMPLE, placement="pocket")
    for path in (ph, sl):
        df = walkcompass.run(path, placement="pocket", lat=45.218, lon=5.807, alt_km=0.2,
                             date=2016.4137)
        assert len(df) == len(base)
        np.testing.assert_allclose(df["t"], base["t"], atol=1e-6)
        np.testing.assert_allclose(df["heading_deg"], base["heading_deg"], atol=0.05)


def test_read_formats():
    paths = walkcompass.find_recordings(DATA / "formats")
    formats = {walkcompass.read(p).format for p in paths}
    assert formats == {"inria-android", "inria-ios", "ms-ilc"}
    for p in paths:
        rec = walkcompass.read(p)
        assert len(rec.accelerometer.t) > 40
        # m/s^2 with gravity: over a second or more of walking the mean is about gravity
        assert 7.0 < np.linalg.norm(rec.accelerometer.xyz.mean(axis=0)) < 12.5
