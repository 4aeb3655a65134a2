#include "walkcompass/local/forward_template.hpp"

#include <cmath>
#include <numbers>

namespace walkcompass {

void ForwardTemplate::normalise() noexcept {
  double mean = 0.0;
  for (double v : value) mean += v;
  mean /= kBins;
  double ss = 0.0;
  for (double& v : value) {
    v -= mean;
    ss += v * v;
  }
  const double rms = std::sqrt(ss / kBins);
  if (rms > 0.0)
    for (double& v : value) v /= rms;
}

}  // namespace walkcompass

namespace walkcompass {
namespace {

// Step-periodic forward-acceleration profiles, 20 bins over the step phase [0, 1) after the heel
// strike, fitted by `walkcompass hwa` on motion-capture traces (docs/research/human-walk-analysis.md; fit and check:
// docs/research/constants-local.md), heel strikes anchored on the acceleration along gravity. The pocket has two: a phone in a front pocket and one in a back pocket feel
// different profiles (`hwa --by-detail`). Zero mean, unit RMS.
constexpr double kPalm[] = {-0.281, -0.657, -0.746, -0.887, -1.11, -1.33, -1.46, -1.24, -0.912, -0.414, 0.0145, 0.336, 0.569, 0.871, 1.16, 1.36, 1.47, 1.46, 1.18, 0.61};
constexpr double kPocket[] = {1.2, 0.149, -0.508, -1.19, -1.74, -1.65, -1.07, -0.842, -0.845, -0.677, -0.328, -0.0418, 0.253, 0.599, 0.882, 1.05, 1.15, 1.2, 1.22, 1.2};  // FrontPocket
constexpr double kBackPocket[] = {-0.856, -1.53, -1.58, -1.54, -1.22, -1.08, -0.98, -0.389, 0.262, 0.592, 0.759, 0.838, 0.791, 0.674, 0.699, 1.06, 1.33, 1.22, 0.765, 0.202};
constexpr double kEar[] = {0.684, -0.644, -1.92, -2.25, -1.73, -0.723, 0.167, 0.0429, -0.428, -0.495, -0.0212, 0.491, 0.594, 0.6, 0.67, 0.813, 0.987, 1.04, 1.02, 1.11};
constexpr double kSwing[] = {0.23, 0.665, 1.69, 2.09, 0.256, -1.92, -2.37, -1.4, -0.432, -0.0191, -0.0301, -0.0831, 0.108, 0.317, 0.605, 0.357, 0.0891, 0.117, 0.11, -0.381};

ForwardTemplate make(const double (&v)[ForwardTemplate::kBins]) {
  ForwardTemplate t;
  for (int i = 0; i < ForwardTemplate::kBins; ++i) t.value[static_cast<std::size_t>(i)] = v[i];
  t.normalise();
  return t;
}

ForwardTemplate make_generic() {
  ForwardTemplate t;
  for (int i = 0; i < ForwardTemplate::kBins; ++i)
    t.value[static_cast<std::size_t>(i)] = kPalm[i] + kPocket[i] + kEar[i];
  t.normalise();
  return t;
}

}  // namespace

const ForwardTemplate& builtin_back_pocket_template() noexcept {
  static const ForwardTemplate t = make(kBackPocket);
  return t;
}

const ForwardTemplate& builtin_forward_template(Placement placement) noexcept {
  static const ForwardTemplate palm = make(kPalm), pocket = make(kPocket), ear = make(kEar),
                               swing = make(kSwing), generic = make_generic();
  switch (placement) {
    case Placement::palm: return palm;
    case Placement::pocket: return pocket;
    case Placement::ear: return ear;
    case Placement::swing: return swing;
    case Placement::unknown: break;
  }
  return generic;
}

}  // namespace walkcompass
