// walkcompass_tilt_error — the attitude filter's tilt error against a motion-capture truth
// (docs/research/north.md, "The tilt of a swinging phone").
//
//   walkcompass_tilt_error [--gain G] [--integral-gain I] [--rejection R]
//                          [--bias-rate-scale S] [--bias-rate-time T]
//                          [--truth-shift DT] [--mag-shift DT] DIR...
//
// (AttitudeSettings' fields; the two shifts, s, move the truth's or the magnetometer's clock, a
// check of their alignment.)
//
// DIR: trace directories whose truth.csv has local_x,y,z and device_heading_deg. At every valid
// truth row the filter's up (device frame, the accelerometer sample nearest in time) is compared
// with the true up, which the truth fixes up to a two-fold choice: it is perpendicular to the
// true walking direction L (horizontal), and the device's y axis projected on the plane normal
// to it lies at the clockwise angle device_heading - walk_heading from L. Of the two solutions
// the one nearer the estimate is taken; rows where y is within 30 deg of vertical (its
// projection, hence device_heading, is ill-defined) give no full tilt. The pitch error along the
// walk, asin(up_est . L), needs no choice and is given on every valid row.
//
// Prints per group (placement, walker = the trace name's first field, disturbance): rows, the
// signed median and the median |.| of the pitch error along the walk, the median / p90 of the
// full tilt error, and the median |compass heading error| of L (instantaneous magnetometer +
// declination) levelled by the filter's up, by the true up, and by the filter's up with the
// walk's hard-iron offset removed (a sphere fit), degrees; then one row per trace (with the
// offset, uT). On stderr per trace: the constant part of the tilt error in the device frame
// (a misaligned truth frame) and the median of what is left about it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "walkcompass/attitude/attitude_filter.hpp"
#include "walkcompass/global/batch.hpp"
#include "walkcompass/io/trace_io.hpp"
#include "walkcompass/trace.hpp"

namespace {

using namespace walkcompass;
constexpr double kDeg = 180.0 / 3.14159265358979323846;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

struct Errors {
  std::vector<double> pitch;  // deg, signed, asin(up_est . L)
  std::vector<double> tilt;   // deg, angle(up_est, up_true)
  std::vector<double> compass_est;   // deg, |compass heading error| levelled by the filter
  std::vector<double> compass_true;  // deg, the same levelled by the true up
  std::vector<double> compass_cal;   // deg, levelled by the filter, hard-iron offset removed
  Vec3 offset = Vec3::Zero();        // uT
  std::vector<Vec3> cross;           // up_est x up_true, device frame (rad, small angles)
};

// deg, clockwise angle from the horizontal part of `north` to that of `dir`, about `up`.
double azimuth_from(const Vec3& north, const Vec3& dir, const Vec3& up) {
  const Vec3 n = north - north.dot(up) * up;
  const Vec3 d = dir - dir.dot(up) * up;
  return std::atan2(-n.cross(d).dot(up), n.dot(d)) * kDeg;
}
double wrap180(double a) { return std::remainder(a, 360.0); }

double g_mag_shift = 0.0;  // s, added to the magnetometer's times only (its lag)
double g_shift = 0.0;  // s, added to the truth's times (a diagnostic of the clocks' alignment)

void measure(const Trace& tr, const AttitudeSettings& s, Errors& out) {
  AttitudeFilter f(s);
  const double decl = settings_for_site(tr.meta, GlobalDirectionSettings{}).declination_deg;
  std::vector<double> ts, tm;
  std::vector<Vec3> ups, mags;
  ts.reserve(tr.accelerometer.size());
  ups.reserve(tr.accelerometer.size());
  for_each_merged(tr, [&](const SensorSample& x) {
    if (x.kind == SensorKind::gyroscope) f.update_gyroscope(x.t, x.v);
    if (x.kind == SensorKind::magnetometer) {
      tm.push_back(x.t);
      mags.push_back(x.v);
    }
    if (x.kind == SensorKind::accelerometer) {
      f.update_accelerometer(x.t, x.v);
      ts.push_back(x.t);
      ups.push_back(f.up_in_device());
    }
  });
  // Hard-iron offset of the magnetometer: the sphere |B - c| = r through all samples (linear
  // least squares), for a diagnostic column (offset removed).
  Vec3 offset = Vec3::Zero();
  if (mags.size() > 10) {
    Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
    Eigen::Vector4d b = Eigen::Vector4d::Zero();
    for (const Vec3& m : mags) {
      const Eigen::Vector4d row(2 * m.x(), 2 * m.y(), 2 * m.z(), 1.0);
      A += row * row.transpose();
      b += row * m.squaredNorm();
    }
    const Eigen::Vector4d x = A.ldlt().solve(b);
    offset = x.head<3>();
  }
  out.offset = offset;
  for (const TruthRow& r : tr.truth) {
    if (!r.valid || !r.local || !r.device_heading_deg || ts.empty()) continue;
    auto it = std::lower_bound(ts.begin(), ts.end(), r.t + g_shift);
    if (it == ts.end()) --it;
    if (it != ts.begin() && r.t + g_shift - *(it - 1) < *it - r.t - g_shift) --it;
    const Vec3 u_est = ups[static_cast<std::size_t>(it - ts.begin())];
    const Vec3 L = r.local->normalized();
    out.pitch.push_back(std::asin(std::clamp(u_est.dot(L), -1.0, 1.0)) * kDeg);
    // u = cos b m/|m| + sin b n, m = y x L, n = L x m / |L x m|; the condition u . m = L_y tan phi.
    const double phi = (*r.device_heading_deg - r.walk_heading_deg) / kDeg;
    const Vec3 m = Vec3::UnitY().cross(L);
    const double sm = m.norm();
    const double ly = L.y();
    if (std::cos(phi) * ly <= 0.0) continue;  // y's projection cannot point that way: bad row
    const double yr = ly * std::tan(phi);      // y . R
    const double yh = std::sqrt(ly * ly + yr * yr);
    if (yh < 0.5 || sm < 1e-6) continue;  // y within 30 deg of vertical
    const double c = std::clamp(yr / sm, -1.0, 1.0);
    const Vec3 mu = m / sm;
    const Vec3 n = L.cross(mu);
    const double sb = std::sqrt(1.0 - c * c);
    const Vec3 u1 = c * mu + sb * n, u2 = c * mu - sb * n;
    const Vec3 u = (u1.dot(u_est) > u2.dot(u_est)) ? u1 : u2;
    out.tilt.push_back(std::acos(std::clamp(u.dot(u_est), -1.0, 1.0)) * kDeg);
    out.cross.push_back(u_est.cross(u));
    if (tm.empty()) continue;
    auto jt = std::lower_bound(tm.begin(), tm.end(), r.t + g_shift + g_mag_shift);
    if (jt == tm.end()) --jt;
    const Vec3 B = mags[static_cast<std::size_t>(jt - tm.begin())];
    out.compass_est.push_back(std::abs(wrap180(azimuth_from(B, L, u_est) + decl - r.walk_heading_deg)));
    out.compass_true.push_back(std::abs(wrap180(azimuth_from(B, L, u) + decl - r.walk_heading_deg)));
    out.compass_cal.push_back(std::abs(wrap180(azimuth_from(B - offset, L, u_est) + decl - r.walk_heading_deg)));
  }
}

}  // namespace

int main(int argc, char** argv) {
  AttitudeSettings s;
  std::vector<std::string> dirs;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto num = [&]() { return std::stod(argv[++i]); };
      if (a == "--gain" && i + 1 < argc) s.gain = num();
      else if (a == "--integral-gain" && i + 1 < argc) s.integral_gain = num();
      else if (a == "--rejection" && i + 1 < argc) s.accel_rejection = num();
      else if (a == "--bias-rate-scale" && i + 1 < argc) s.bias_rate_scale = num();
      else if (a == "--bias-rate-time" && i + 1 < argc) s.bias_rate_time = num();
      else if (a == "--truth-shift" && i + 1 < argc) g_shift = num();
      else if (a == "--mag-shift" && i + 1 < argc) g_mag_shift = num();
      else dirs.push_back(a);
    }
  } catch (const std::exception&) {
    std::cerr << "walkcompass_tilt_error: an option takes a number\n";
    return 2;
  }
  if (dirs.empty()) {
    std::cerr << "usage: walkcompass_tilt_error [--gain G] [--integral-gain I] [--rejection R] "
                 "[--bias-rate-scale S] [--bias-rate-time T] [--truth-shift DT] [--mag-shift DT] DIR...\n";
    return 2;
  }
  std::map<std::string, Errors> groups;
  std::vector<std::string> rows;
  for (const std::string& d : dirs) {
    Trace tr;
    try {
      tr = io::read_trace(d);
    } catch (const std::exception& e) {
      std::cerr << d << ": " << e.what() << '\n';
      return 2;
    }
    if (!tr.has_truth) continue;
    Errors e;
    measure(tr, s, e);
    if (e.pitch.empty()) continue;
    const std::string name = tr.meta.trace;
    const std::string walker = name.substr(0, name.find('_'));
    const std::string dist = tr.meta.magnetic_disturbance.value_or(false) ? "dist" : "nodist";
    const std::string key = std::string(to_string(tr.meta.placement)) + " " + walker + " " + dist;
    Errors& g = groups[key];
    g.pitch.insert(g.pitch.end(), e.pitch.begin(), e.pitch.end());
    g.tilt.insert(g.tilt.end(), e.tilt.begin(), e.tilt.end());
    g.compass_est.insert(g.compass_est.end(), e.compass_est.begin(), e.compass_est.end());
    g.compass_true.insert(g.compass_true.end(), e.compass_true.begin(), e.compass_true.end());
    g.compass_cal.insert(g.compass_cal.end(), e.compass_cal.begin(), e.compass_cal.end());
    std::vector<double> ap(e.pitch.size());
    std::transform(e.pitch.begin(), e.pitch.end(), ap.begin(), [](double x) { return std::abs(x); });
    // The tilt error's constant part in the device frame (a misaligned truth frame would give
    // a constant rotation) and what is left about it, deg.
    Vec3 mean = Vec3::Zero();
    for (const Vec3& c : e.cross) mean += c;
    if (!e.cross.empty()) mean /= static_cast<double>(e.cross.size());
    std::vector<double> left;
    for (const Vec3& c : e.cross) left.push_back(std::asin(std::min(1.0, (c - mean).norm())) * kDeg);
    std::fprintf(stderr, "%-40s constant %5.1f deg (%5.2f %5.2f %5.2f), left median %5.1f\n", name.c_str(),
                 std::asin(std::min(1.0, mean.norm())) * kDeg, mean.x(), mean.y(), mean.z(),
                 quantile(left, 0.5));
    char buf[256];
    std::snprintf(buf, sizeof buf, "%-40s %6zu %6.1f %6.1f %6zu %6.1f %6.1f %6.1f %6.1f %6.1f  off %5.1f %5.1f %5.1f", name.c_str(),
                  e.pitch.size(), quantile(e.pitch, 0.5), quantile(ap, 0.5), e.tilt.size(),
                  quantile(e.tilt, 0.5), quantile(e.tilt, 0.9), quantile(e.compass_est, 0.5),
                  quantile(e.compass_true, 0.5), quantile(e.compass_cal, 0.5), e.offset.x(), e.offset.y(), e.offset.z());
    rows.push_back(buf);
  }
  std::printf("%-24s %6s %7s %7s %6s %6s %6s %6s %6s %6s\n", "group", "rows", "pitchmd", "|pitch|", "tiltn",
              "tilt50", "tilt90", "cmpEst", "cmpTru", "cmpCal");
  for (const auto& [k, e] : groups) {
    std::vector<double> ap(e.pitch.size());
    std::transform(e.pitch.begin(), e.pitch.end(), ap.begin(), [](double x) { return std::abs(x); });
    std::printf("%-24s %6zu %7.1f %7.1f %6zu %6.1f %6.1f %6.1f %6.1f %6.1f\n", k.c_str(), e.pitch.size(),
                quantile(e.pitch, 0.5), quantile(ap, 0.5), e.tilt.size(), quantile(e.tilt, 0.5),
                quantile(e.tilt, 0.9), quantile(e.compass_est, 0.5), quantile(e.compass_true, 0.5),
                quantile(e.compass_cal, 0.5));
  }
  std::printf("\n");
  for (const auto& r : rows) std::printf("%s\n", r.c_str());
  return 0;
}
