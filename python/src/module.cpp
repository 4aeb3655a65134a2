// walkcompass Python package — the C++ extension walkcompass._walkcompass (pybind11). The
// Python side (python/walkcompass/__init__.py) turns what it returns into numpy arrays and
// pandas DataFrames; everything here is the library's own code, run as `walkcompass run` and
// `walkcompass eval` run it (tools/walkcompass/run_trace.cpp, cmd_eval.cpp).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "settings.hpp"
#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/evaluate.hpp"
#include "walkcompass/global/batch.hpp"
#include "walkcompass/io/input_error.hpp"
#include "walkcompass/io/recording.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace py = pybind11;

namespace walkcompass::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A recording as read: the trace, and what the reader did.
struct Recording {
  std::string path;
  Trace trace;
  io::InputSummary summary;
  io::ReadReport report;
};

std::vector<std::pair<std::string, SettingValue>> settings_of(const py::dict& kwargs) {
  std::vector<std::pair<std::string, SettingValue>> kv;
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::cast<std::string>(key);
    if (value.is_none()) continue;  // None: the default
    SettingValue v;
    if (py::isinstance<py::bool_>(value)) {
      v.kind = SettingValue::Kind::flag;
      v.flag = value.cast<bool>();
    } else if (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value)) {
      v.kind = SettingValue::Kind::number;
      v.number = value.cast<double>();
    } else if (py::isinstance<py::str>(value)) {
      v.kind = SettingValue::Kind::text;
      v.text = value.cast<std::string>();
    } else {
      throw SettingError(name, "must be a string, a number or True/False, not " +
                                   py::cast<std::string>(py::str(value.get_type())));
    }
    kv.emplace_back(name, std::move(v));
  }
  return kv;
}

Recording read_path(const std::string& path, const RunOptions& o) {
  Recording r;
  r.path = path;
  io::ReadOptions ro;
  ro.strict = o.strict;
  ro.summary = &r.summary;
  ro.report = &r.report;
  if (o.columns) ro.columns = *o.columns;
  r.trace = io::read_recording(path, ro);
  return r;
}

/// Sensor samples as a (N, 4) array: t (s), x, y, z.
py::array_t<double> samples_array(const std::vector<SensorSample>& samples) {
  py::array_t<double> a({static_cast<py::ssize_t>(samples.size()), py::ssize_t{4}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto k = static_cast<py::ssize_t>(i);
    m(k, 0) = samples[i].t;
    for (int j = 0; j < 3; ++j) m(k, j + 1) = samples[i].v[j];
  }
  return a;
}

py::dict meta_dict(const TraceMeta& m) {
  py::dict d;
  d["dataset"] = m.dataset;
  d["trace"] = m.trace;
  d["device"] = m.device;
  d["os"] = m.os;
  d["placement"] = m.placement_label;
  d["placement_class"] = std::string(to_string(m.placement));
  d["placement_detail"] = m.placement_detail;
  d["magnetic_disturbance"] = m.magnetic_disturbance ? py::cast(*m.magnetic_disturbance) : py::none();
  d["environment"] = m.environment;
  if (m.location) {
    d["lat_deg"] = m.location->lat_deg;
    d["lon_deg"] = m.location->lon_deg;
    d["alt_m"] = m.location->alt_m;
  } else {
    d["lat_deg"] = py::none();
    d["lon_deg"] = py::none();
    d["alt_m"] = py::none();
  }
  d["date_year"] = m.date_year ? py::cast(*m.date_year) : py::none();
  d["truth_kind"] = m.truth_kind;
  d["licence"] = m.licence;
  d["notes"] = m.notes;
  return d;
}

py::dict truth_dict(const Trace& t) {
  const auto n = static_cast<py::ssize_t>(t.truth.size());
  py::array_t<double> time(n), heading(n), lx(n), ly(n), lz(n), dev(n);
  py::array_t<bool> valid(n);
  const double nan = std::nan("");
  for (py::ssize_t i = 0; i < n; ++i) {
    const TruthRow& r = t.truth[static_cast<std::size_t>(i)];
    time.mutable_at(i) = r.t;
    heading.mutable_at(i) = r.walk_heading_deg;
    valid.mutable_at(i) = r.valid;
    lx.mutable_at(i) = r.local ? (*r.local)[0] : nan;
    ly.mutable_at(i) = r.local ? (*r.local)[1] : nan;
    lz.mutable_at(i) = r.local ? (*r.local)[2] : nan;
    dev.mutable_at(i) = r.device_heading_deg.value_or(nan);
  }
  py::dict d;
  d["t"] = time;
  d["walk_heading_deg"] = heading;
  d["valid"] = valid;
  d["local_x"] = lx;
  d["local_y"] = ly;
  d["local_z"] = lz;
  d["device_heading_deg"] = dev;
  return d;
}

py::dict summary_dict(const io::InputSummary& s) {
  py::list streams;
  for (const auto& st : s.streams) {
    py::list reasons;
    for (const auto& r : st.reasons) {
      py::dict rd;
      rd["reason"] = r.reason;
      rd["count"] = r.count;
      rd["lines"] = r.lines;
      rd["example"] = r.example;
      reasons.append(rd);
    }
    py::dict sd;
    sd["name"] = st.name;
    sd["file"] = st.file;
    sd["read"] = st.read;
    sd["used"] = st.used;
    sd["rejected"] = st.rejected;
    sd["reasons"] = reasons;
    streams.append(sd);
  }
  py::dict d;
  d["streams"] = streams;
  d["warnings"] = s.warnings;
  std::ostringstream text;
  io::print_summary(text, s, "");
  d["text"] = text.str();
  return d;
}

py::dict report_dict(const io::ReadReport& r) {
  py::dict d;
  d["format"] = std::string(io::to_string(r.format));
  d["files"] = r.files;
  d["clock"] = r.clock;
  d["units"] = r.units;
  d["notes"] = r.notes;
  d["ignored"] = r.ignored;
  return d;
}

/// The column names of `walkcompass run`, from the library's own header line.
std::vector<std::string> step_columns() {
  std::ostringstream os;
  io::write_step_header(os);
  std::string line = os.str();
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  std::vector<std::string> names;
  std::stringstream ss(line);
  for (std::string item; std::getline(ss, item, ',');) names.push_back(item);
  return names;
}

/// Step events as columns (the order and names of step_columns()): exact doubles, NaN where the
/// CSV has an empty field.
py::dict event_columns(const std::vector<StepEvent>& events) {
  const auto n = static_cast<py::ssize_t>(events.size());
  const double nan = std::nan("");
  std::map<std::string, py::array_t<double>> f;
  for (const char* k : {"t", "local_x", "local_y", "local_z", "heading_deg", "heading_sigma_deg",
                        "compass_heading_deg", "north_x", "north_y", "north_z", "step_period",
                        "impact", "local_sigma_deg"})
    f.emplace(k, py::array_t<double>(n));
  py::array_t<std::uint64_t> step(n);
  py::array_t<std::uint32_t> flags(n);
  py::list leg, placement, north_source;
  for (py::ssize_t i = 0; i < n; ++i) {
    const StepEvent& e = events[static_cast<std::size_t>(i)];
    auto set = [&](const char* k, double v) { f.at(k).mutable_at(i) = v; };
    set("t", e.t);
    for (int k = 0; k < 3; ++k) {
      static constexpr const char* L[3] = {"local_x", "local_y", "local_z"};
      static constexpr const char* N[3] = {"north_x", "north_y", "north_z"};
      set(L[k], e.local ? (*e.local)[k] : nan);
      set(N[k], e.north_device ? (*e.north_device)[k] : nan);
    }
    set("heading_deg", e.heading_deg.value_or(nan));
    set("heading_sigma_deg", e.heading_sigma_deg.value_or(nan));
    set("compass_heading_deg", e.compass_heading_deg.value_or(nan));
    set("step_period", e.step_period);
    set("impact", e.impact);
    set("local_sigma_deg", e.local_sigma_deg.value_or(nan));
    step.mutable_at(i) = e.step;
    flags.mutable_at(i) = e.flags;
    leg.append(std::string(to_string(e.leg)));
    placement.append(std::string(to_string(e.placement)));
    north_source.append(std::string(e.north_source));
  }
  py::dict d;
  for (const auto& name : step_columns()) {
    if (name == "step") d["step"] = step;
    else if (name == "flags") d["flags"] = flags;
    else if (name == "leg") d["leg"] = leg;
    else if (name == "placement") d["placement"] = placement;
    else if (name == "north_source") d["north_source"] = north_source;
    else if (auto it = f.find(name); it != f.end()) d[name.c_str()] = it->second;
    else throw std::logic_error("walkcompass: run column '" + name + "' has no binding");
  }
  return d;
}

/// What `walkcompass run` does after reading: the estimator over every sample in merged time
/// order (with --smooth, north smoothed over the whole recording afterwards).
std::vector<StepEvent> run_events(const Trace& trace, const RunOptions& o) {
  const EstimatorSettings settings = make_settings(o, trace.meta);
  std::vector<StepEvent> events = run_estimator(trace, settings);
  if (o.smooth)
    attach_headings(events,
                    smoothed_headings_for(trace, events, settings.global, settings.attitude));
  return events;
}

/// Every recording at or below `root`, as `walkcompass eval` finds them: path -> native (a
/// walkcompass trace directory) or raw (any other format the readers detect).
void find_recordings(const std::string& root, std::map<std::string, bool>& out) {
  namespace fs = std::filesystem;
  const io::RecordingFormat top = io::detect_format(root);
  if (top != io::RecordingFormat::unknown && top != io::RecordingFormat::walkcompass) {
    out[root] = false;
    return;
  }
  if (!fs::is_directory(root)) throw InputError(root, 0, "not a recording walkcompass can read");
  for (auto& d : io::find_traces(root)) out[d] = true;
  std::error_code ec;
  fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec);
  for (const fs::recursive_directory_iterator end; !ec && it != end; it.increment(ec)) {
    std::error_code ec2;
    const std::string p = it->path().string();
    if (it->is_directory(ec2)) {
      const io::RecordingFormat f = io::detect_format(p);
      if (f == io::RecordingFormat::unknown) continue;
      it.disable_recursion_pending();  // a recording: its files are its own
      if (f != io::RecordingFormat::walkcompass) out[p] = false;
    } else if (const auto ext = it->path().extension(); ext == ".txt" || ext == ".csv") {
      const io::RecordingFormat f = io::detect_format(p);
      if (f == io::RecordingFormat::ms_ilc || f == io::RecordingFormat::ipin ||
          f == io::RecordingFormat::phyphox_raw)
        out[p] = false;
    }
  }
}

/// `walkcompass eval CORPUS...` as its JSON report (eval::write_json), with the same estimator
/// runs per recording (and the complementary-north control run).
std::string evaluate_json(const std::vector<std::string>& roots, const RunOptions& o,
                          bool with_events) {
  namespace fs = std::filesystem;
  eval::EvalReport report;
  report.method = o.method;
  report.placement_forced = o.placement == "meta";
  std::map<std::string, bool> found;
  for (const auto& root : roots) {
    std::error_code ec;
    if (!fs::exists(root, ec)) throw InputError(root, 0, "no such file or directory");
    find_recordings(root, found);
  }
  for (const auto& [path, native] : found) {
    const fs::path p(path);
    std::error_code ec;
    if (native && !fs::exists(p / "truth.csv", ec) && !fs::exists(p / "steps.csv", ec)) {
      report.skipped.emplace_back(path, "no truth.csv or steps.csv");
      continue;
    }
    try {
      io::InputSummary summary;
      io::ReadOptions ro;
      ro.strict = o.strict;
      ro.summary = &summary;
      const Trace trace = native ? io::read_trace(path, ro) : io::read_recording(path, ro);
      if (!trace.has_truth && !trace.has_steps) {
        report.skipped.emplace_back(path, "no truth or reference steps in the recording");
        continue;
      }
      const EstimatorSettings settings = make_settings(o, trace.meta);
      std::vector<StepEvent> events = run_estimator(trace, settings);
      if (o.smooth)
        attach_headings(events,
                        smoothed_headings_for(trace, events, settings.global, settings.attitude));
      eval::TraceResult r = eval::evaluate_trace(trace, events, report.settings);
      if (trace.has_truth) {
        EstimatorSettings control = settings;
        control.global.source = NorthSource::complementary;
        eval::merge_baseline(
            r, eval::evaluate_trace(trace, run_estimator(trace, control), report.settings));
      }
      report.traces.push_back(std::move(r));
    } catch (const std::exception& e) {
      report.failed.emplace_back(path, e.what());
    }
  }
  report.groups = eval::aggregate(report.traces, report.settings);
  report.confusion = eval::confusion_matrix(report.traces);
  std::ostringstream os;
  eval::write_json(os, report, with_events);
  return os.str();
}

/// The streaming estimator with numpy blocks in.
class PyEstimator {
 public:
  explicit PyEstimator(const RunOptions& o) : est_(make_settings(o, TraceMeta{})) {}

  /// Pushes blocks of samples of each sensor (t (N,), xyz (N, 3)), merged in time order the way
  /// for_each_merged orders a recording (ties: accelerometer, gyroscope, magnetometer).
  void push(const Array& ta, const Array& a, const Array& tg, const Array& g, const Array& tm,
            const Array& m) {
    const Array* t[3] = {&ta, &tg, &tm};
    const Array* v[3] = {&a, &g, &m};
    std::size_t n[3];
    const double* tp[3];
    const double* vp[3];
    for (int k = 0; k < 3; ++k) {
      n[k] = static_cast<std::size_t>(t[k]->shape(0));
      if (t[k]->ndim() != 1 || v[k]->ndim() != 2 || v[k]->shape(1) != 3 ||
          v[k]->shape(0) != t[k]->shape(0))
        throw std::invalid_argument(std::string(to_string(static_cast<SensorKind>(k))) +
                                    ": need t of shape (N,) and xyz of shape (N, 3)");
      tp[k] = t[k]->data();
      vp[k] = v[k]->data();
    }
    py::gil_scoped_release release;
    std::size_t i[3] = {0, 0, 0};
    SensorSample s;
    while (i[0] < n[0] || i[1] < n[1] || i[2] < n[2]) {
      int best = -1;
      double tb = 0.0;
      for (int k = 0; k < 3; ++k) {
        if (i[k] >= n[k]) continue;
        const double tk = tp[k][i[k]];
        if (best < 0 || tk < tb) {
          best = k;
          tb = tk;
        }
      }
      const auto b = static_cast<std::size_t>(best);
      s.kind = static_cast<SensorKind>(best);
      s.t = tb;
      s.v = Vec3(vp[b][3 * i[b]], vp[b][3 * i[b] + 1], vp[b][3 * i[b] + 2]);
      ++i[b];
      est_.push(s);
      drain();
    }
  }

  void finish() {
    est_.finish();
    drain();
  }

  /// The events emitted since the last poll (as columns, event_columns).
  py::dict poll() {
    std::vector<StepEvent> out;
    out.swap(pending_);
    return event_columns(out);
  }

  [[nodiscard]] std::size_t rejected() const { return est_.rejected_samples(); }
  [[nodiscard]] std::size_t gap_resets() const { return est_.gap_resets(); }
  [[nodiscard]] std::size_t dropped_events() const { return est_.dropped_events(); }

 private:
  // Polled after every sample (the estimator keeps at most 512 unpolled events).
  void drain() {
    StepEvent e;
    while (est_.poll(e)) pending_.push_back(e);
  }

  Estimator est_;
  std::vector<StepEvent> pending_;
};

}  // namespace
}  // namespace walkcompass::python

PYBIND11_MODULE(_walkcompass, m) {
  using namespace walkcompass;
  using namespace walkcompass::python;
  m.doc() = "walkcompass C++ extension (use the walkcompass package, not this module)";

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      // walkcompass.InputError(file, line, message): a ValueError with the file and line.
      py::object cls = py::module_::import("walkcompass._errors").attr("InputError");
      py::object err = cls(e.file(), e.line(), e.message());
      PyErr_SetObject(cls.ptr(), err.ptr());
    } catch (const python::SettingError& e) {
      py::object cls = py::module_::import("walkcompass._errors").attr("SettingError");
      py::object err = cls(e.name(), e.what());
      PyErr_SetObject(cls.ptr(), err.ptr());
    }
  });

  py::class_<Recording>(m, "_Recording")
      .def_readonly("path", &Recording::path)
      .def_property_readonly("accelerometer", [](const Recording& r) { return samples_array(r.trace.accelerometer); })
      .def_property_readonly("gyroscope", [](const Recording& r) { return samples_array(r.trace.gyroscope); })
      .def_property_readonly("magnetometer", [](const Recording& r) { return samples_array(r.trace.magnetometer); })
      .def_property_readonly("truth", [](const Recording& r) { return truth_dict(r.trace); })
      .def_property_readonly("has_truth", [](const Recording& r) { return r.trace.has_truth; })
      .def_property_readonly("steps", [](const Recording& r) { return r.trace.steps; })
      .def_property_readonly("has_steps", [](const Recording& r) { return r.trace.has_steps; })
      .def_property_readonly("meta", [](const Recording& r) { return meta_dict(r.trace.meta); })
      .def_property_readonly("summary", [](const Recording& r) { return summary_dict(r.summary); })
      .def_property_readonly("report", [](const Recording& r) { return report_dict(r.report); });

  m.def("setting_names", &setting_names);
  m.def("step_columns", &step_columns);
  m.def("check_settings", [](const py::dict& kw) { (void)parse_options(settings_of(kw)); });
  m.def("read", [](const std::string& path, const py::dict& kw) {
    const RunOptions o = parse_options(settings_of(kw));
    py::gil_scoped_release release;
    return read_path(path, o);
  });
  m.def("run_path", [](const std::string& path, const py::dict& kw) {
    const RunOptions o = parse_options(settings_of(kw));
    std::vector<StepEvent> events;
    {
      py::gil_scoped_release release;
      events = run_events(read_path(path, o).trace, o);
    }
    return event_columns(events);
  });
  m.def("run_recording", [](const Recording& r, const py::dict& kw) {
    const RunOptions o = parse_options(settings_of(kw));
    if (o.strict || o.columns)
      throw python::SettingError(o.strict ? "strict" : "columns",
                         "is a reading setting: give it to walkcompass.read()");
    std::vector<StepEvent> events;
    {
      py::gil_scoped_release release;
      events = run_events(r.trace, o);
    }
    return event_columns(events);
  });
  m.def("find_recordings", [](const std::vector<std::string>& roots) {
    std::map<std::string, bool> found;
    for (const auto& root : roots) find_recordings(root, found);
    std::vector<std::string> paths;
    for (const auto& [p, native] : found) paths.push_back(p);
    return paths;
  });
  m.def("evaluate_json", [](const std::vector<std::string>& roots, bool with_events,
                            const py::dict& kw) {
    const RunOptions o = parse_options(settings_of(kw));
    if (o.columns) throw python::SettingError("columns", "is not an evaluation setting");
    py::gil_scoped_release release;
    return evaluate_json(roots, o, with_events);
  });

  py::class_<PyEstimator>(m, "_Estimator")
      .def(py::init([](const py::dict& kw) {
        const RunOptions o = parse_options(settings_of(kw));
        for (const char* offline : {"smooth", "strict", "columns"})
          if (kw.contains(offline) && !kw[offline].is_none() &&
              (std::string(offline) != "smooth" || o.smooth))
            throw python::SettingError(offline, "is not a streaming setting (walkcompass.run has it)");
        if (o.placement == "meta")
          throw python::SettingError("placement", "'meta' needs a recording (walkcompass.run has it)");
        return PyEstimator(o);
      }))
      .def("push", &PyEstimator::push)
      .def("finish", &PyEstimator::finish)
      .def("poll", &PyEstimator::poll)
      .def_property_readonly("rejected_samples", &PyEstimator::rejected)
      .def_property_readonly("gap_resets", &PyEstimator::gap_resets)
      .def_property_readonly("dropped_events", &PyEstimator::dropped_events);
}
