// walkcompass-placement-features — dumps the placement classifier's features at every step event
// (one CSV row per event), for the recordings given and optionally each re-mounted, so that
// scripts/fit_placement.py can fit and score the classifier (docs/research/placement.md).
//
//   walkcompass-placement-features [--remount N] [--remount-seed S] [--frame-free] -o out.csv DIR...
//
// --frame-free: the estimator runs the frame-free rules (PlacementSettings::frame_free), whose
// posture-change restart also shapes the features.
// DIR: trace directories (meta.json + sensor CSVs). Mounts as `walkcompass eval --remount`
// (the palm's about the screen normal, the others uniform).
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "walkcompass/estimator.hpp"
#include "walkcompass/eval/remount.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace {

using namespace walkcompass;

void dump(const Trace& trace, const std::string& name, std::size_t mount, bool frame_free,
          std::ostream& out) {
  EstimatorSettings settings;
  settings.placement.frame_free = frame_free;
  Estimator est{settings};
  StepEvent e;
  const std::string walker = name.substr(0, name.find('_'));
  std::string detail = trace.meta.placement_detail;  // free text: no commas in a CSV field
  for (char& c : detail)
    if (c == ',' || c == '\n') c = ';';
  auto emit = [&]() {
    while (est.poll(e)) {
      const PlacementFeatures f = est.placement_features();
      out << name << ',' << walker << ',' << to_string(trace.meta.placement) << ','
          << detail << ',' << mount << ',' << e.t << ','
          << to_string(e.placement) << ',' << f.up.x() << ',' << f.up.y() << ',' << f.up.z()
          << ',' << f.gyro_rms << ',' << f.accel_rms << ',' << f.peak << ',' << f.weight << ','
          << f.gyro_vertical_rms << ',' << f.accel_vertical_rms << ','
          << f.accel_horizontal_rms << ',' << f.step_swing << '\n';
    }
  };
  for_each_merged(trace, [&](const SensorSample& s) {
    est.push(s);
    emit();
  });
  est.finish();
  emit();
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t remount = 0;
  std::uint64_t seed = 1;
  std::string out_path;
  bool frame_free = false;
  std::vector<std::string> dirs;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--remount" && i + 1 < argc) {
        remount = std::stoul(argv[++i]);
      } else if (a == "--remount-seed" && i + 1 < argc) {
        seed = std::stoull(argv[++i]);
      } else if (a == "--frame-free") {
        frame_free = true;
      } else if (a == "-o" && i + 1 < argc) {
        out_path = argv[++i];
      } else {
        dirs.push_back(a);
      }
    }
  } catch (const std::exception&) {
    std::cerr << "walkcompass-placement-features: --remount and --remount-seed take a whole number\n";
    return 2;
  }
  if (out_path.empty() || dirs.empty()) {
    std::cerr << "usage: walkcompass-placement-features [--remount N] [--remount-seed S] "
                 "[--frame-free] -o out.csv DIR...\n";
    return 2;
  }
  // The same draws as eval --remount.
  const auto any = eval::draw_mounts(remount, seed, eval::MountKind::any);
  const auto palm = eval::draw_mounts(remount, eval::palm_mount_seed(seed), eval::MountKind::palm);
  std::ofstream out(out_path);
  if (!out) {
    std::cerr << "walkcompass-placement-features: " << out_path << ": cannot write\n";
    return 1;
  }
  out << "trace,walker,placement,detail,mount,t,decided,up_x,up_y,up_z,gyro_rms,accel_rms,peak,"
         "weight,gyro_vertical_rms,accel_vertical_rms,accel_horizontal_rms,step_swing\n";
  try {
    for (const std::string& dir : dirs) {
      const Trace trace = io::read_trace(dir);
      std::string name = dir;
      while (!name.empty() && name.back() == '/') name.pop_back();
      name = name.substr(name.find_last_of('/') + 1);
      const auto& qs = eval::mount_kind_of(trace.meta.placement) == eval::MountKind::palm ? palm : any;
      for (std::size_t m = 0; m <= qs.size(); ++m)
        dump(m == 0 ? trace : eval::remount(trace, qs[m - 1]), name, m, frame_free, out);
    }
  } catch (const std::exception& ex) {
    std::cerr << "walkcompass-placement-features: " << ex.what() << '\n';
    return 1;
  }
  return 0;
}
