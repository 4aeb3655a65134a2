// walkcompass simulate -o DIR: a synthetic walk with exact ground truth, as a trace directory.
#include <cstddef>
#include <filesystem>
#include <cstdint>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "walkcompass/io/trace_io.hpp"
#include "walkcompass/sim/population.hpp"
#include "walkcompass/sim/simulator.hpp"

namespace walkcompass::cli {
namespace {

struct SimArgs {
  std::string output;
  std::string placement = "palm";
  std::string side = "right";
  double duration_s = 60.0;
  std::string path = "straight";
  std::uint64_t seed = 1;
  double cadence = 1.8;
  double step_length = 0.7;
  double cadence_variation = 0.02;
  double heading_deg = 30.0;
  double yaw = 0.0, pitch = 0.0, roll = 0.0;
  bool random_orientation = false;
  double accel_rate = 100.0, gyro_rate = 100.0, mag_rate = 50.0;
  double jitter = 0.0005;
  std::vector<double> gyro_bias;
  std::vector<double> accel_bias;
  double noise_scale = 1.0;
  double saturation = 0.0;
  std::vector<double> earth_field{23.0, 1.0, 40.0};
  std::vector<std::string> dipoles;
  std::size_t population = 0;  ///< walkers to draw (0: one walker, the settings as given)
};

Vec3 one_or_three(const std::vector<double>& v, const std::string& option) {
  if (v.empty()) return Vec3::Zero();
  if (v.size() == 1) return Vec3::Constant(v[0]);
  if (v.size() == 3) return Vec3(v[0], v[1], v[2]);
  throw CLI::ValidationError(option, "expects one value (all axes) or three (x y z)");
}

sim::Dipole parse_dipole(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string field;
  while (std::getline(in, field, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(field, &used));
      if (used != field.size()) throw std::invalid_argument(field);
    } catch (const std::exception&) {
      throw CLI::ValidationError("--dipole", "'" + text + "': '" + field + "' is not a number");
    }
  }
  if (v.size() != 6) {
    throw CLI::ValidationError("--dipole", "'" + text + "': expected x,y,z,mx,my,mz (6 numbers)");
  }
  return {Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5])};
}

sim::SimSettings make_sim_settings(const SimArgs& a) {
  sim::SimSettings s;
  s.seed = a.seed;
  s.duration_s = a.duration_s;
  try {
    s.path = sim::parse_path(a.path, a.duration_s);
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError("--path", e.what());
  }
  s.initial_heading_deg = a.heading_deg;
  s.cadence_steps_per_s = a.cadence;
  s.step_length_m = a.step_length;
  s.cadence_variation = a.cadence_variation;
  s.placement = placement_from_string(a.placement);
  s.phone_on_right = a.side == "right";
  s.phone_yaw_deg = a.yaw;
  s.phone_pitch_deg = a.pitch;
  s.phone_roll_deg = a.roll;
  s.random_orientation = a.random_orientation;
  s.accel_rate_hz = a.accel_rate;
  s.gyro_rate_hz = a.gyro_rate;
  s.mag_rate_hz = a.mag_rate;
  s.jitter_s = a.jitter;
  s.accel_noise_mps2 *= a.noise_scale;
  s.gyro_noise_radps *= a.noise_scale;
  s.mag_noise_uT *= a.noise_scale;
  s.gyro_bias_radps = one_or_three(a.gyro_bias, "--gyro-bias");
  s.accel_bias_mps2 = one_or_three(a.accel_bias, "--accel-bias");
  s.accel_saturation_mps2 = a.saturation;
  s.earth_field_ned_uT = Vec3(a.earth_field[0], a.earth_field[1], a.earth_field[2]);
  for (const std::string& d : a.dipoles) s.dipoles.push_back(parse_dipole(d));
  return s;
}

// `simulate --population N`: N walkers drawn from the seed, each written as OUTPUT/NAME.
void write_population(const SimArgs& a, const sim::SimSettings& base) {
  const auto members = sim::draw_population(base, a.population, a.seed);
  std::size_t steps = 0;
  for (const auto& m : members) {
    Trace trace;
    try {
      trace = sim::simulate(m.settings);
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError("simulate", m.name + ": " + e.what());
    }
    trace.meta.dataset = "sim-population";
    trace.meta.trace = m.name;
    trace.meta.placement_detail = m.description;
    io::write_trace(trace, (std::filesystem::path(a.output) / m.name).string());
    steps += trace.steps.size();
  }
  std::cerr << "walkcompass: wrote " << members.size() << " walkers under " << a.output
            << " (placements palm, pocket, swing, ear in turn; path "
            << sim::describe_path(base.path) << ", population seed " << a.seed << "): " << steps
            << " heel strikes\n";
}

constexpr const char* kSimulateHelp =
    "Write a synthetic walk with exact ground truth as a trace directory (format v1):\n"
    "accelerometer.csv, gyroscope.csv, magnetometer.csv, truth.csv (10 Hz: walk heading,\n"
    "valid, local walking direction in the phone frame, device heading), steps.csv (true heel\n"
    "strikes of both feet) and meta.json (dataset \"sim\", truth \"sim\", the settings).\n"
    "A body walks the --path; its pelvis bounces at step frequency (lowest just after each\n"
    "heel strike), brakes after each heel strike and sways sideways at stride frequency; each\n"
    "heel strike sends a short impact pulse (larger for the leg on the phone's side). The phone\n"
    "rides the trunk (palm), the front of the thigh (pocket), the end of a swinging arm\n"
    "(swing) or the head (ear), rotated by --phone-yaw/pitch/roll. The sensors are derived\n"
    "exactly from that motion, then sampled with jitter, noise and bias.\n"
    "World: east-north-up, origin on the ground at the start; the walker starts facing\n"
    "--heading. Phone frame: x right of the screen, y top edge, z out of the screen.";

constexpr const char* kSimulateFooter =
    "PATH: a name or comma-separated items (durations in s, angles in deg, positive = right):\n"
    "  straight          walk straight (1 s standing at each end; uses --duration)\n"
    "  uturn             walk, U-turn, walk back (uses --duration)\n"
    "  turns             walk 8 s, turn 90 deg right over 2 s, walk 8 s, turn left, ...\n"
    "  backward          walk forward half the time, then backward (uses --duration)\n"
    "  walk:S            walk forward S seconds\n"
    "  back:S            walk backward S seconds (facing the same way, travelling opposite)\n"
    "  stand:S           stand still S seconds\n"
    "  turn:DEG:S        turn DEG degrees over S seconds while walking\n"
    "  uturn[:S[:DEG]]   turn 180 (or DEG) degrees over 1.5 (or S) seconds, walking slowly\n"
    "Example: --path \"stand:2,walk:20,turn:90:3,walk:10,uturn,back:10,stand:1\"\n"
    "A path made of items is as long as its items (--duration is then ignored). Speed ramps\n"
    "take 1 s from standstill to walking. Truth rows are valid while walking at more than half\n"
    "speed and turning slower than 45 deg/s.\n"
    "Phone mounts before the rotation: palm flat, screen up, top edge forward; pocket top edge\n"
    "up along the thigh, screen forward; swing x down, top edge forward; ear screen to the head.\n"
    "The rotation is R_mount * Rz(yaw) * Rx(pitch) * Ry(roll), in the phone's own axes.";

// The walker, the path and the phone's mount (options in --help order).
void add_walker_options(CLI::App& cmd, SimArgs& a) {
  cmd.add_option("--placement", a.placement, "where the phone is carried: palm | pocket | swing | ear")
      ->check(CLI::IsMember({"palm", "pocket", "swing", "ear"}))
      ->capture_default_str();
  cmd.add_option("--side", a.side, "the walker's side that holds the phone: right | left")
      ->check(CLI::IsMember({"right", "left"}))
      ->capture_default_str();
  cmd.add_option("--duration", a.duration_s, "s, length of a named path (straight, uturn, ...)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--path", a.path, "a path name or items, see PATH below")->capture_default_str();
  cmd.add_option("--seed", a.seed, "random seed: the same seed gives the same trace")
      ->capture_default_str();
  cmd.add_option("--heading", a.heading_deg, "deg clockwise from true north the walker first faces")
      ->capture_default_str();
  cmd.add_option("--cadence", a.cadence, "steps/s (two steps make one stride)")
      ->check(CLI::Range(0.2, 4.0))
      ->capture_default_str();
  cmd.add_option("--step-length", a.step_length, "m per step; speed = cadence * step length")
      ->check(CLI::Range(0.0, 2.0))
      ->capture_default_str();
  cmd.add_option("--cadence-variation", a.cadence_variation,
                 "relative std of a slow drift of the cadence (0 = metronome)")
      ->check(CLI::Range(0.0, 0.25))
      ->capture_default_str();
  cmd.add_option("--phone-yaw", a.yaw, "deg, phone rotation about its z (screen normal) after the mount")
      ->capture_default_str();
  cmd.add_option("--phone-pitch", a.pitch, "deg, then about its x (palm: 30 ~ reading the screen)")
      ->capture_default_str();
  cmd.add_option("--phone-roll", a.roll, "deg, then about its y (top-edge axis)")->capture_default_str();
  cmd.add_flag("--random-orientation", a.random_orientation,
               "add a uniformly random phone rotation drawn from the seed");
}

// The sensors: rates, jitter, noise, biases, saturation.
void add_sensor_options(CLI::App& cmd, SimArgs& a) {
  cmd.add_option("--accel-rate", a.accel_rate, "Hz, accelerometer rate")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  cmd.add_option("--gyro-rate", a.gyro_rate, "Hz, gyroscope rate (0 = no gyroscope.csv)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  cmd.add_option("--mag-rate", a.mag_rate, "Hz, magnetometer rate (0 = no magnetometer.csv)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  cmd.add_option("--jitter", a.jitter, "s, std of the sample-time jitter (clipped at 0.45 period)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--noise-scale", a.noise_scale,
                 "multiplies the white-noise std of all sensors (1 = 0.03 m/s^2, 0.002 rad/s, "
                 "0.4 uT; 0 = exact)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--gyro-bias", a.gyro_bias, "rad/s, constant gyroscope bias: one value or X Y Z")
      ->expected(1, 3)
      ->allow_extra_args();
  cmd.add_option("--accel-bias", a.accel_bias, "m/s^2, constant accelerometer bias: one value or X Y Z")
      ->expected(1, 3)
      ->allow_extra_args();
  cmd.add_option("--accel-saturation", a.saturation, "m/s^2, clip each accelerometer axis at +-this (0 = off)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
}

// The magnetic field: the Earth's and interferers.
void add_field_options(CLI::App& cmd, SimArgs& a) {
  cmd.add_option("--earth-field", a.earth_field, "uT, Earth field as NORTH EAST DOWN (down > 0 in the north)")
      ->expected(3)
      ->capture_default_str();
  cmd.add_option("--dipole", a.dipoles,
                 "a magnetic interferer \"x,y,z,mx,my,mz\": position in m (east, north, up from the "
                 "start, on the ground) and moment in A*m^2 (a steel beam ~ 1-50); repeatable")
      ->expected(1)
      ->take_all();
}

// One walker, written as the trace directory --output.
void write_one(const SimArgs& a, const sim::SimSettings& settings) {
  Trace trace;
  try {
    trace = sim::simulate(settings);
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError("simulate", e.what());
  }
  io::write_trace(trace, a.output);
  std::size_t valid = 0;
  for (const TruthRow& r : trace.truth) valid += r.valid ? 1u : 0u;
  const double length = trace.truth.empty() ? 0.0 : trace.truth.back().t;
  std::cerr << "walkcompass: wrote " << a.output << ": " << length << " s, placement "
            << to_string(settings.placement) << ", path " << sim::describe_path(settings.path)
            << ", seed " << settings.seed << "\n"
            << "walkcompass:   " << trace.accelerometer.size() << " accelerometer, "
            << trace.gyroscope.size() << " gyroscope, " << trace.magnetometer.size()
            << " magnetometer samples; " << trace.truth.size() << " truth rows (" << valid
            << " valid); " << trace.steps.size() << " heel strikes; " << settings.dipoles.size()
            << " magnetic interferer(s)\n";
}

}  // namespace

void register_simulate(CLI::App& app) {
  auto* cmd = app.add_subcommand("simulate", kSimulateHelp);
  cmd->footer(kSimulateFooter);
  auto a = std::make_shared<SimArgs>();
  cmd->add_option("-o,--output", a->output, "trace directory to write (created; files overwritten)")
      ->required();
  add_walker_options(*cmd, *a);
  add_sensor_options(*cmd, *a);
  add_field_options(*cmd, *a);
  cmd->add_option("--population", a->population,
                  "write N walkers instead of one, each its own trace directory under --output\n"
                  "(pop-0001-palm, ...): gait, arm, grip and pocket drawn from the --seed, the\n"
                  "placements palm, pocket, swing, ear in turn; --path, sensor and field options\n"
                  "apply to all (docs/research/generalisation.md lists the ranges)")
      ->check(CLI::Range(1, 100000));
  cmd->callback([a] {
    const sim::SimSettings settings = make_sim_settings(*a);
    if (a->population > 0) {
      write_population(*a, settings);
      return;
    }
    write_one(*a, settings);
  });
}

}  // namespace walkcompass::cli
