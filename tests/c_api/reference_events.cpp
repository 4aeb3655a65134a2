// walkcompass — reference events from the C++ API for the C API test (c_api_test.c).
//
//   reference_events TRACE_DIR OUT_FILE [--placement NAME] [--method hwa|paper] [--north SRC]
//                    [--site LAT,LON,ALT_KM,YEAR]
//
// Reads the trace with walkcompass::io::read_trace, runs walkcompass::run_estimator (the same
// default settings as wc_settings_default, with the same overrides) and writes one line per event
// in the format c_api_test writes.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "walkcompass/estimator.hpp"
#include "walkcompass/global/batch.hpp"
#include "walkcompass/io/trace_io.hpp"

namespace {

int placement_code(walkcompass::Placement p) {
  // The values of wc_placement (walkcompass.h); spelled out so that this file does not depend on
  // the C API it checks.
  switch (p) {
    case walkcompass::Placement::unknown: return 0;
    case walkcompass::Placement::palm: return 1;
    case walkcompass::Placement::pocket: return 2;
    case walkcompass::Placement::swing: return 3;
    case walkcompass::Placement::ear: return 4;
  }
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: reference_events TRACE_DIR OUT_FILE [--placement P] [--method M] [--north SRC]"
                 " [--site LAT,LON,ALT_KM,YEAR]\n");
    return 2;
  }
  try {
    walkcompass::EstimatorSettings settings;
    for (int a = 3; a + 1 < argc; a += 2) {
      const std::string opt = argv[a], val = argv[a + 1];
      if (opt == "--placement") {
        settings.placement.forced = walkcompass::placement_from_string(val);
      } else if (opt == "--method") {
        settings.local.method =
            val == "paper" ? walkcompass::LdeMethod::paper : walkcompass::LdeMethod::hwa;
      } else if (opt == "--north") {
        const auto src = walkcompass::north_source_from_string(val);
        if (!src) {
          std::fprintf(stderr, "unknown north source %s\n", val.c_str());
          return 2;
        }
        settings.global.source = *src;
      } else if (opt == "--site") {
        walkcompass::TraceMeta site;
        double lat = 0.0, lon = 0.0, alt_km = 0.0, year = 0.0;
        if (std::sscanf(val.c_str(), "%lf,%lf,%lf,%lf", &lat, &lon, &alt_km, &year) != 4) {
          std::fprintf(stderr, "--site wants LAT,LON,ALT_KM,YEAR\n");
          return 2;
        }
        site.location = walkcompass::GeoLocation{lat, lon, alt_km * 1000.0};
        site.date_year = year;
        settings.global = walkcompass::settings_for_site(site, settings.global);
      } else {
        std::fprintf(stderr, "unknown option %s\n", opt.c_str());
        return 2;
      }
    }
    const walkcompass::Trace trace = walkcompass::io::read_trace(argv[1]);
    const auto events = walkcompass::run_estimator(trace, settings);
    std::FILE* out = std::fopen(argv[2], "w");
    if (!out) {
      std::fprintf(stderr, "cannot write %s\n", argv[2]);
      return 1;
    }
    std::fprintf(out, "# walkcompass events %zu\n", events.size());
    for (const auto& e : events) {
      const walkcompass::Vec3 local = e.local.value_or(walkcompass::Vec3::Zero());
      std::fprintf(out, "%llu %.17g %d %d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %u",
                   static_cast<unsigned long long>(e.step), e.t,
                   e.leg == walkcompass::Leg::primary ? 0 : 1, placement_code(e.placement),
                   e.local ? 1 : 0, local.x(), local.y(), local.z(), e.gravity_dir.x(),
                   e.gravity_dir.y(), e.gravity_dir.z(), e.step_period, e.impact,
                   static_cast<unsigned>(e.flags));
      std::fprintf(out, " %d %.17g %.17g %d %.17g %.17g\n", e.heading_deg ? 1 : 0,
                   e.heading_deg.value_or(0.0), e.heading_sigma_deg.value_or(0.0),
                   e.compass_heading_deg ? 1 : 0, e.compass_heading_deg.value_or(0.0),
                   e.local_sigma_deg.value_or(0.0));
    }
    if (std::fclose(out) != 0) return 1;
    std::printf("reference_events: %zu events\n", events.size());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "reference_events: %s\n", e.what());
    return 1;
  }
}
