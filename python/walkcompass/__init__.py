"""walkcompass: the walking direction of a person from a phone's sensors, held any way.

The estimator of WalkCompass (MobiSys 2014) as a library: numpy arrays in, pandas DataFrames
out. The numbers are those of the ``walkcompass`` command (the same C++ code runs here).

Conventions everywhere (docs/trace-format.md):

- time ``t`` in seconds, on the recording's clock (starting near 0);
- accelerometer in m/s^2, gravity included (a phone lying still reads about +9.81 on z);
- gyroscope in rad/s, counter-clockwise positive (right-hand rule);
- magnetometer in microtesla (uT);
- vectors in the phone's own frame, Android axes: x to the right of the screen, y to its top
  edge, z out of the screen;
- headings in degrees clockwise from true north (magnetic north when the recording's site and
  date are unknown), [0, 360).

Functions: :func:`read`, :func:`run`, :class:`Estimator`, :func:`evaluate`, :func:`batch`,
:func:`find_recordings`. Bad input raises :class:`InputError` (a ``ValueError`` with ``file``
and ``line``); an unknown or out-of-range setting raises :class:`SettingError` (a
``ValueError`` with the setting's ``name``).
"""
import collections
import json

import numpy as np
import pandas as pd

from . import _walkcompass
from ._batch import batch
from ._errors import InputError, SettingError

__all__ = ["read", "run", "Estimator", "evaluate", "batch", "find_recordings", "settings",
           "Recording", "Sensor", "InputError", "SettingError", "STEP_COLUMNS"]
__version__ = "0.1.0"

#: The columns of :func:`run`'s DataFrame: exactly those of ``walkcompass run``'s CSV.
STEP_COLUMNS = tuple(_walkcompass.step_columns())

Sensor = collections.namedtuple("Sensor", ["t", "xyz"])
Sensor.__doc__ = """One sensor's samples: ``t`` (N,) in s, ``xyz`` (N, 3) in the phone frame
(accelerometer m/s^2 with gravity, gyroscope rad/s, magnetometer uT; Android axes)."""


def settings():
    """The names of the settings :func:`run`, :class:`Estimator` and :func:`evaluate` take:
    the options of ``walkcompass run`` without the dashes, '-' written '_' (``--north robust``
    is ``north="robust"``, ``--palm-axis-prior 0.5`` is ``palm_axis_prior=0.5``, ``--smooth`` is
    ``smooth=True``; the site: ``lat``, ``lon`` (degrees), ``alt_km``, ``date`` (decimal year or
    "YYYY-MM-DD"); reading: ``strict``, ``columns``). ``walkcompass run --help`` says what
    each does and its range."""
    return list(_walkcompass.setting_names())


def _sensor(array):
    return Sensor(np.ascontiguousarray(array[:, 0]), np.ascontiguousarray(array[:, 1:4]))


class Recording:
    """A recording as :func:`read` returns it, in the walkcompass conventions whatever its
    format (module docstring: s, m/s^2 with gravity, rad/s, uT, phone frame with Android axes).

    Attributes:
        path: what was read.
        format: the format detected ("walkcompass", "phyphox", "sensor-logger", "ms-ilc",
            "ipin", "inria-android", "inria-ios", "phyphox-raw", "csv").
        accelerometer, gyroscope, magnetometer: :class:`Sensor` (t (N,) s, xyz (N, 3));
            N = 0 for a sensor the recording lacks.
        truth: pandas DataFrame of the ground truth (t s, walk_heading_deg degrees from true
            north, valid, local_x/_y/_z unit vector in the phone frame, device_heading_deg;
            NaN where absent), or None without truth.
        steps: numpy array of the true foot-contact times (s), or None.
        meta: dict of what meta.json (or the format) says: dataset, device, os, placement,
            lat_deg, lon_deg, alt_m, date_year, ...
        summary: the reader's summary: ``streams`` (a DataFrame: per stream the rows read,
            used and rejected, with the reasons and first line numbers), ``warnings`` (gaps,
            rate changes, clock jumps, saturation) and ``text`` (as ``walkcompass run``
            prints it).
        report: what the reader converted: dict with format, files, clock, units, notes,
            ignored.
    """

    def __init__(self, native):
        self._native = native
        self.path = native.path
        self.accelerometer = _sensor(native.accelerometer)
        self.gyroscope = _sensor(native.gyroscope)
        self.magnetometer = _sensor(native.magnetometer)
        self.truth = pd.DataFrame(native.truth) if native.has_truth else None
        self.steps = np.asarray(native.steps, dtype=float) if native.has_steps else None
        self.meta = native.meta
        self.report = native.report
        self.format = self.report["format"]
        s = native.summary
        self.summary = {"streams": pd.DataFrame(s["streams"],
                                                columns=["name", "file", "read", "used",
                                                         "rejected", "reasons"]),
                        "warnings": list(s["warnings"]), "text": s["text"]}

    def __repr__(self):
        return (f"<walkcompass.Recording {self.path!r} ({self.format}): "
                f"{len(self.accelerometer.t)} accelerometer, {len(self.gyroscope.t)} gyroscope, "
                f"{len(self.magnetometer.t)} magnetometer samples>")


def read(path, *, columns=None, strict=False):
    """Reads a recording in any format ``walkcompass run`` reads: a walkcompass trace
    directory, a phyphox or Sensor Logger export, a Microsoft indoor-location (ms-ilc) log, an
    IPIN logfile, an Inria benchmark folder, or any CSV file with ``columns`` (the map of
    ``walkcompass run --columns``, e.g. ``"t=time_ms:ms,ax=acc_x:g,ay=acc_y,az=acc_z"``).

    Rows that cannot be used are skipped and counted in ``summary``; with ``strict=True`` the
    first one raises :class:`InputError`. Returns a :class:`Recording`.
    """
    return Recording(_walkcompass.read(str(path), {"columns": columns, "strict": strict}))


_TEXT_COLUMNS = ("leg", "placement", "north_source")
_INT_COLUMNS = {"step": np.uint64, "flags": np.uint32}


def _frame(columns):
    """The events' columns as a DataFrame with fixed dtypes (also when there are none)."""
    df = pd.DataFrame({name: columns[name] for name in STEP_COLUMNS})
    return df.astype({name: object if name in _TEXT_COLUMNS else _INT_COLUMNS.get(name, float)
                      for name in STEP_COLUMNS})


def run(recording, **settings):
    """The walking direction at every heel strike of a recording: ``walkcompass run``.

    ``recording``: a path (any format :func:`read` reads) or a :class:`Recording`.
    ``settings``: the options of ``walkcompass run`` by name (see :func:`settings`), e.g.
    ``north="robust"``, ``placement="pocket"``, ``smooth=True``, ``lat=48.2``, ``lon=16.4``,
    ``date="2025-06-01"``; ``strict`` and ``columns`` with a path.

    Returns a DataFrame, one row per heel strike, with exactly the CSV's columns
    (:data:`STEP_COLUMNS`): t (s), step, leg, placement, local_x/_y/_z (unit, phone frame),
    heading_deg, heading_sigma_deg, compass_heading_deg (degrees from north), north_x/_y/_z
    (unit, phone frame), north_source, step_period (s), impact (m/s^2), flags (bit set),
    local_sigma_deg. Values are the exact doubles the CSV rounds (t, step_period, impact to 4
    decimals; local_*, north_* to 5; headings to 3; local_sigma_deg to 2); NaN where the CSV
    has an empty field, "" for an empty north_source.
    """
    if isinstance(recording, Recording):
        return _frame(_walkcompass.run_recording(recording._native, settings))
    return _frame(_walkcompass.run_path(str(recording), settings))


def _block(name, block):
    if block is None:
        return np.zeros(0), np.zeros((0, 3))
    if isinstance(block, tuple) and len(block) == 2:
        t, xyz = block
    else:
        a = np.asarray(block, dtype=float)
        if a.ndim != 2 or a.shape[1] != 4:
            raise ValueError(f"{name}: need (t, xyz) or an (N, 4) array of t, x, y, z")
        t, xyz = a[:, 0], a[:, 1:4]
    t = np.ascontiguousarray(t, dtype=float)
    xyz = np.ascontiguousarray(xyz, dtype=float).reshape(-1, 3) if np.size(xyz) else np.zeros((0, 3))
    if t.ndim != 1 or xyz.shape[0] != t.shape[0]:
        raise ValueError(f"{name}: t has {t.shape} values but xyz has shape {xyz.shape}")
    return t, xyz


class Estimator:
    """The streaming estimator: push blocks of samples as they arrive, poll the step events.

    ``settings`` as :func:`run` (not ``smooth``, ``strict``, ``columns`` or ``placement="meta"``,
    which need a whole recording); the site by ``lat``, ``lon``, ``date`` (else headings are
    from magnetic north).

    Samples must come in time order: each :meth:`push` merges its blocks by time (ties:
    accelerometer, gyroscope, magnetometer, as :func:`run` orders a recording), so blocks cut at
    the same time for every sensor give the events :func:`run` gives. A sample older than the
    previous one is ignored and counted (``rejected_samples``).
    """

    def __init__(self, **settings):
        self._native = _walkcompass._Estimator(settings)

    def push(self, accelerometer=None, gyroscope=None, magnetometer=None):
        """One block per sensor, each ``(t, xyz)`` (t (N,) s, xyz (N, 3) phone frame) or an
        (N, 4) array of t, x, y, z: accelerometer m/s^2 with gravity, gyroscope rad/s,
        magnetometer uT."""
        a = _block("accelerometer", accelerometer)
        g = _block("gyroscope", gyroscope)
        m = _block("magnetometer", magnetometer)
        self._native.push(a[0], a[1], g[0], g[1], m[0], m[1])

    def finish(self):
        """End of the recording: the steps still waiting for samples are estimated."""
        self._native.finish()

    def poll_frame(self):
        """The events emitted since the last poll, as :func:`run`'s DataFrame."""
        return _frame(self._native.poll())

    def poll(self):
        """The events emitted since the last poll, as a list of dicts (keys: STEP_COLUMNS)."""
        return self.poll_frame().to_dict("records")

    @property
    def rejected_samples(self):
        """Samples ignored (older than the previous one, or not finite)."""
        return self._native.rejected_samples

    @property
    def gap_resets(self):
        """Times the state was reset by a sensor gap longer than 1 s."""
        return self._native.gap_resets


def find_recordings(*roots):
    """Every recording at or below the given folders, as ``walkcompass eval`` finds them
    (trace directories and raw recordings of any format), sorted by path."""
    return list(_walkcompass.find_recordings([str(r) for r in roots]))


_STAT_KEYS = ("n", "median_deg", "p75_deg", "p90_deg")


def _flat(prefix, d):
    return {f"{prefix}_{k}": v for k, v in d.items()}


def evaluate(*corpus, events=False, **settings):
    """``walkcompass eval CORPUS...``: accuracy against the ground truth of every recording
    at or below the given paths (trace directories with truth.csv or steps.csv, raw
    recordings with waypoints), per dataset and placement, beside the baselines.

    ``settings`` as :func:`run` (e.g. ``north="imt"``, ``placement="meta"``).
    Returns a dict of DataFrames (errors in degrees, shares in [0, 1]):

    - ``local``: local walking direction per (dataset, placement, method): n, median_deg,
      p75_deg, p90_deg, flip_share, the same for straight walking, coverage_share,
      local_sigma_coverage;
    - ``heading``: global heading per (dataset, placement, disturbance): median/p75/p90 of the
      heading, the raw compass, the complementary baseline, north only, ...;
    - ``steps``: step detection per group with steps.csv;
    - ``traces``: per (trace, method), the columns of ``local``;
    - ``confusion``: placement classifier vs meta.json, traces (``confusion_events``: events);
    - ``failed``, ``skipped``: recordings not evaluated and why;
    and ``report``: the whole JSON report of ``walkcompass eval --json`` as a dict (with
    ``events=True``: the per-event errors too).
    """
    report = json.loads(_walkcompass.evaluate_json([str(c) for c in corpus], events, settings))

    def method_rows(item, keys):
        rows = []
        for method, stats in item.get("methods", {}).items():
            row = {k: item.get(k) for k in keys}
            row["method"] = method
            row.update(stats)
            row.update(_flat("coverage", item.get("coverage", {})))
            if "local_sigma_coverage" in item:
                row["local_sigma_coverage"] = item["local_sigma_coverage"]
            rows.append(row)
        return rows

    local = [r for g in report["groups"]
             for r in method_rows(g, ("dataset", "placement", "os", "traces",
                                      "traces_with_local_truth"))]
    traces = [r for t in report["traces"]
              for r in method_rows(t, ("path", "dataset", "trace", "placement", "os",
                                       "majority_placement", "events", "events_with_local"))]
    heading = []
    for g in report["heading_groups"]:
        row = {k: v for k, v in g.items() if not isinstance(v, dict)}
        for k, v in g.items():
            if isinstance(v, dict):
                row.update(_flat(k, v))
        heading.append(row)
    steps = []
    for g in report["groups"]:
        if "steps" in g and isinstance(g["steps"], dict):
            row = {k: g.get(k) for k in ("dataset", "placement", "os")}
            row.update(g["steps"])
            steps.append(row)
    conf = report["confusion"]
    columns = conf["columns"]
    confusion = pd.DataFrame([r["traces"] for r in conf["rows"]], columns=columns,
                             index=[r["meta_placement"] for r in conf["rows"]])
    confusion_events = pd.DataFrame([r["events"] for r in conf["rows"]], columns=columns,
                                    index=[r["meta_placement"] for r in conf["rows"]])
    for c in (confusion, confusion_events):
        c.index.name = "meta_placement"
    return {
        "local": pd.DataFrame(local),
        "heading": pd.DataFrame(heading),
        "steps": pd.DataFrame(steps),
        "traces": pd.DataFrame(traces),
        "confusion": confusion,
        "confusion_events": confusion_events,
        "failed": pd.DataFrame(report["failed"], columns=["path", "error"]),
        "skipped": pd.DataFrame(report["skipped"], columns=["path", "reason"]),
        "report": report,
    }
