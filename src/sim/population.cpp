// walkcompass — a population of simulated walkers (see population.hpp).
#include "walkcompass/sim/population.hpp"

#include <array>
#include <cstdio>
#include <random>
#include <sstream>

namespace walkcompass::sim {

std::vector<PopulationMember> draw_population(const SimSettings& base, std::size_t n,
                                              std::uint64_t seed) {
  constexpr std::array<Placement, 4> kCycle = {Placement::palm, Placement::pocket,
                                               Placement::swing, Placement::ear};
  std::mt19937_64 rng(seed);
  auto uni = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto coin = [&rng]() { return std::uniform_int_distribution<int>(0, 1)(rng) == 1; };
  auto pick4 = [&rng]() { return std::uniform_int_distribution<int>(0, 3)(rng); };

  std::vector<PopulationMember> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    PopulationMember m;
    SimSettings& s = m.settings;
    s = base;
    s.placement = kCycle[i % kCycle.size()];
    s.seed = rng();
    // Every draw below is made for every walker (in this order), whatever its placement, so
    // that walker i's gait does not depend on which placement the earlier walkers had.
    s.cadence_steps_per_s = uni(1.5, 2.1);
    s.step_length_m = uni(0.55, 0.85);
    s.bounce_amplitude_m = uni(0.008, 0.03);
    s.trunk_yaw_deg = uni(1.0, 6.0);
    s.thigh_swing_deg = uni(9.0, 17.0);
    s.initial_heading_deg = uni(0.0, 360.0);
    s.phone_on_right = coin();
    const double arm_amp = uni(6.0, 30.0), arm_phase = uni(-45.0, 45.0);
    const bool bent = coin();
    const double elbow = bent ? uni(30.0, 60.0) : uni(0.0, 10.0);
    const int grip = pick4();  // swing: top edge forward, up, down, backward
    const bool screen_in = coin();
    const double pocket_depth = uni(0.12, 0.28);
    const bool top_down = coin();
    const double tilt_x = uni(-15.0, 15.0), tilt_y = uni(-15.0, 15.0), tilt_z = uni(-15.0, 15.0);
    const double palm_pitch = uni(10.0, 45.0), palm_yaw = uni(-10.0, 10.0), palm_roll = uni(-8.0, 8.0);
    const double palm_tx = uni(0.2, 0.5);

    std::ostringstream d;
    d.precision(3);
    d << "population walker " << i + 1 << ": cadence " << s.cadence_steps_per_s
      << " steps/s, step " << s.step_length_m << " m, bounce " << s.bounce_amplitude_m
      << " m, hip yaw " << s.trunk_yaw_deg << " deg, " << (s.phone_on_right ? "right" : "left")
      << " side";
    switch (s.placement) {
      case Placement::palm:
        s.phone_pitch_deg = palm_pitch;
        s.phone_yaw_deg = palm_yaw;
        s.phone_roll_deg = palm_roll;
        s.palm_transmission = palm_tx;
        d << "; palm pitch " << palm_pitch << ", yaw " << palm_yaw << ", roll " << palm_roll
          << " deg, transmission " << palm_tx;
        break;
      case Placement::pocket:
        s.pocket_depth_m = pocket_depth;
        s.phone_yaw_deg = (top_down ? 180.0 : 0.0) + tilt_z;
        s.phone_pitch_deg = tilt_x;
        s.phone_roll_deg = (screen_in ? 180.0 : 0.0) + tilt_y;
        d << "; pocket depth " << pocket_depth << " m, top edge " << (top_down ? "down" : "up")
          << ", screen " << (screen_in ? "in" : "out") << ", tilt " << tilt_x << '/' << tilt_y
          << '/' << tilt_z << " deg";
        break;
      case Placement::swing: {
        constexpr std::array<double, 4> kGripYaw = {0.0, 90.0, -90.0, 180.0};
        constexpr std::array<const char*, 4> kGripName = {"forward", "up", "down", "backward"};
        const auto g = static_cast<std::size_t>(grip);
        s.arm_swing_deg = arm_amp;
        s.arm_swing_phase_deg = arm_phase;
        s.elbow_flexion_deg = elbow;
        s.phone_yaw_deg = kGripYaw[g] + tilt_z;
        s.phone_pitch_deg = tilt_x;
        s.phone_roll_deg = (screen_in ? 180.0 : 0.0) + tilt_y;
        d << "; arm swing " << arm_amp << " deg, phase " << arm_phase << " deg, elbow "
          << (bent ? "bent " : "straight ") << elbow << " deg, top edge " << kGripName[g]
          << ", screen " << (screen_in ? "in" : "out");
        break;
      }
      case Placement::ear:
        s.phone_yaw_deg = tilt_z;
        s.phone_pitch_deg = tilt_x;
        s.phone_roll_deg = tilt_y;
        d << "; ear tilt " << tilt_x << '/' << tilt_y << '/' << tilt_z << " deg";
        break;
      case Placement::unknown: break;
    }
    char name[64];
    std::snprintf(name, sizeof name, "pop-%04zu-%s", i + 1, std::string(to_string(s.placement)).c_str());
    m.name = name;
    m.description = d.str();
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace walkcompass::sim
