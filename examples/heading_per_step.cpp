// walkcompass example (C++): the walking heading at every heel strike of a recording.
//
//   heading_per_step_cpp RECORDING
//
// RECORDING: a walkcompass trace directory (e.g. data/sample) or any raw export `walkcompass run`
// reads. The recording's meta.json gives the site (true north from the World Magnetic Model);
// without one the headings are from magnetic north. Links walkcompass::walkcompass (the streaming
// core and the readers). Prints "t_s,heading_deg" per step with a heading.
#include <cstdio>
#include <exception>

#include "walkcompass/estimator.hpp"
#include "walkcompass/global/batch.hpp"
#include "walkcompass/io/recording.hpp"
#include "walkcompass/validate.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s RECORDING\n", argv[0]);
    return 2;
  }
  try {
    const walkcompass::Trace trace = walkcompass::io::read_recording(argv[1]);
    walkcompass::EstimatorSettings settings;
    // Site and date from meta.json: declination, field strength and dip there.
    settings.global = walkcompass::settings_for_site(trace.meta, settings.global);
    for (const walkcompass::SettingError& e : walkcompass::validate(settings)) {
      std::fprintf(stderr, "bad setting: %s\n", e.message().c_str());
      return 2;
    }
    walkcompass::Estimator estimator(settings);
    std::printf("t_s,heading_deg\n");
    walkcompass::StepEvent event;
    const auto print_steps = [&] {
      while (estimator.poll(event))
        if (event.heading_deg) std::printf("%.3f,%.1f\n", event.t, *event.heading_deg);
    };
    // The samples in time order, as a phone delivers them (each sensor at its own rate).
    for (const walkcompass::SensorSample& sample : walkcompass::merged_samples(trace)) {
      estimator.push(sample);
      print_steps();
    }
    estimator.finish();  // the end of the recording: the last strides
    print_steps();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[1], e.what());
    return 1;
  }
  return 0;
}
