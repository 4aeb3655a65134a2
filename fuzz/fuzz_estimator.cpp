// libFuzzer target: the streaming core, walkcompass::Estimator and the C API (walkcompass.h), fed
// arbitrary sample sequences decoded from the input:
//   bytes 0-1   settings (placement, method and a table of edge values for the tunables);
//   then ops    one byte each: low 2 bits 0..2 = push a sample of that sensor, 3 = control
//               (poll all / poll one / finish / reset, from bits 2-3; resets after the
//               fourth are ignored);
//               for a push, bits 2-4 pick the time step (zero, small, typical, negative, absolute
//               raw double, huge jump, NaN/Inf/extreme, long gap) and bits 5-7 the values
//               (walking-like synthetic signal of a fuzzed amplitude, small numbers from a byte,
//               raw doubles, NaN/Inf/extremes).
// The same sequence goes to a C++ Estimator and to a C handle. Nothing may crash, hang, leak or
// trip a sanitizer; the C API must not let an exception out (it would abort here).
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "capi/settings.hpp"
#include "walkcompass/estimator.hpp"
#include "walkcompass/walkcompass.h"

namespace {

class Bytes {
 public:
  Bytes(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  [[nodiscard]] bool empty() const noexcept { return i_ >= n_; }
  std::uint8_t byte() noexcept { return i_ < n_ ? d_[i_++] : 0; }
  double raw() noexcept {
    std::uint8_t b[8] = {};
    for (auto& x : b) x = byte();
    double v;
    std::memcpy(&v, b, sizeof v);
    return v;
  }

 private:
  const std::uint8_t* d_;
  std::size_t n_;
  std::size_t i_ = 0;
};

double special(std::uint8_t b) noexcept {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double table[] = {std::numeric_limits<double>::quiet_NaN(), inf, -inf, DBL_MAX, -DBL_MAX,
                          1e300, -1e300, 1e18, -1e18, DBL_MIN, -DBL_MIN, 4.9e-324, 0.0, -0.0,
                          1e-300, 9.80665};
  return table[b % (sizeof table / sizeof table[0])];
}

double value(Bytes& in, int mode, double t, int axis) noexcept {
  switch (mode) {
    case 0:
    case 1:
    case 2: {  // walking-like: gravity on one axis plus a 2 Hz bounce, fuzzed amplitude
      const double amp = in.byte() * 0.05;
      const double base = axis == 1 ? 9.81 : 0.0;
      return base + amp * std::sin(2.0 * 3.14159265358979 * 2.0 * t + axis);
    }
    case 3:
    case 4: return (static_cast<int>(in.byte()) - 128) * 0.1;
    case 5: return in.raw();
    default: return special(in.byte());
  }
}

double next_time(Bytes& in, int mode, double t) noexcept {
  switch (mode) {
    case 0: return t;
    case 1: return t + in.byte() * 1e-4;
    case 2: return t + 0.01;
    case 3: return t - in.byte() * 1e-3;
    case 4: return in.raw();
    case 5: return t + 1e6 * (1 + in.byte());
    case 6: return special(in.byte());
    default: return t + in.byte() * 0.05;
  }
}

void settings_from(Bytes& in, wc_settings& c) {
  wc_settings_default(&c);
  const std::uint8_t a = in.byte();
  const std::uint8_t b = in.byte();
  c.placement = a % 5;
  c.method = (a / 5) % 2;
  c.north_source = (a / 10) % 6;  // every wc_north_source
  c.palm_complementary_north = (b >> 7) & 1;
  c.palm_turn_lead_s = (a & 0x20) ? 0.0 : 0.5;
  c.north_spread_scale_ut = (b & 0x40) ? 0.0 : 8.0;  // µT: readings alike, or the default
  if ((a & 0x80) == 0) return;  // defaults, apart from placement and method
  const double history[] = {5.0, 0.05, 0.5, 10.0};
  const double gap[] = {1.0, 1e-3, 0.1, 100.0};
  const double interval[][2] = {{0.28, 1.6}, {0.01, 0.02}, {1.0, 10.0}, {0.28, 0.29}};
  c.history_s = history[b & 3];
  c.gap_reset_s = gap[(b >> 2) & 3];
  c.step_min_interval_s = interval[(b >> 4) & 3][0];
  c.step_max_interval_s = interval[(b >> 4) & 3][1];
  c.step_min_prominence = (b & 0x40) ? 0.0 : 0.6;
  c.warmup_steps = (b & 0x80) ? 0 : 2;
  c.attitude_gain = (a & 0x40) ? 0.0 : 0.5;
}

// The C++ settings of the same C settings, mapped as wc_create maps them (src/capi/settings.hpp).
walkcompass::EstimatorSettings to_cpp(const wc_settings& c) {
  walkcompass::EstimatorSettings s;
  std::string why;
  if (!walkcompass::capi::to_estimator_settings(c, s, why)) __builtin_trap();  // wc_create took them
  return s;
}

void drain(walkcompass::Estimator& est, wc_estimator* h) {
  walkcompass::StepEvent e;
  while (est.poll(e)) {
  }
  wc_step_event ce;
  while (h != nullptr && wc_poll(h, &ce) == 1) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  wc_settings cs;
  settings_from(in, cs);
  wc_estimator* h = nullptr;
  if (wc_create(&cs, &h) != WC_OK) __builtin_trap();  // the table holds valid settings only
  walkcompass::Estimator est(to_cpp(cs));
  double t = 0.0;
  constexpr int kMaxResets = 4;
  int resets = 0;
  while (!in.empty()) {
    const std::uint8_t op = in.byte();
    const int kind = op & 3;
    if (kind == 3) {
      walkcompass::StepEvent e;
      wc_step_event ce;
      switch ((op >> 2) & 3) {
        case 0: drain(est, h); break;
        case 1:
          (void)est.poll(e);
          (void)wc_poll(h, &ce);
          break;
        case 2:
          est.finish();
          (void)wc_finish(h);
          break;
        default:
          // A reset rebuilds the estimator (its buffers are sized by history_s: ~10 ms each
          // under ASan): a few per input exercise it, hundreds only slow the fuzzer down.
          if (++resets > kMaxResets) break;
          est.reset();
          (void)wc_reset(h);
          t = 0.0;
          break;
      }
      continue;
    }
    t = next_time(in, (op >> 2) & 7, t);
    walkcompass::SensorSample s;
    s.kind = static_cast<walkcompass::SensorKind>(kind);
    s.t = t;
    const int vmode = op >> 5;
    for (int axis = 0; axis < 3; ++axis) s.v[axis] = value(in, vmode, t, axis);
    est.push(s);
    switch (kind) {
      case 0: (void)wc_push_accelerometer(h, s.t, s.v.x(), s.v.y(), s.v.z()); break;
      case 1: (void)wc_push_gyroscope(h, s.t, s.v.x(), s.v.y(), s.v.z()); break;
      default: (void)wc_push_magnetometer(h, s.t, s.v.x(), s.v.y(), s.v.z()); break;
    }
    if (!std::isfinite(t)) t = 0.0;  // keep later time steps meaningful
    if ((op & 0x1c) == 0) drain(est, h);
  }
  est.finish();
  (void)wc_finish(h);
  drain(est, h);
  (void)wc_rejected_samples(h);
  (void)wc_last_error(h);
  wc_destroy(h);
  return 0;
}
