// walkcompass — a population of simulated walkers: each draws its gait (cadence, step length,
// bounce, hip rotation), its arm (swing amplitude and phase, bent or straight) and how it
// carries the phone (grip, pocket side and depth, the phone's orientation in the pocket) from
// ranges around the single walker of simulator.hpp, so that an evaluation over the population
// measures what a rule owes to one walker's habits (docs/research/generalisation.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "walkcompass/sim/simulator.hpp"

namespace walkcompass::sim {

/// One walker of a population: the settings to simulate and a short description.
struct PopulationMember {
  std::string name;         ///< "pop-0007-pocket": index (from 1) and placement
  SimSettings settings;     ///< `base` with the drawn walker and carriage
  std::string description;  ///< the drawn values, for meta.json's placement_detail
};

/// `n` walkers drawn from `seed` (std::mt19937_64). Placements cycle palm, pocket, swing, ear
/// (walker i gets the (i mod 4)-th), so every placement has n/4 walkers. Ranges (uniform):
/// cadence 1.5..2.1 steps/s, step length 0.55..0.85 m, bounce 0.008..0.03 m, trunk (hip) yaw
/// 1..6 deg, thigh swing 9..17 deg; swing: arm amplitude 6..30 deg, phase -45..45 deg, elbow
/// straight (0..10 deg) or bent (30..60 deg), grip top edge forward or backward, screen out or
/// in; pocket: side left or right, depth 0.12..0.28 m below the hip, top edge up or down,
/// screen out or in, +-15 deg tilt; palm: pitch 10..45 deg, yaw +-10 deg, roll +-8 deg,
/// transmission 0.2..0.5; ear: side, yaw/pitch/roll +-15 deg. Each walker's seed is drawn too.
/// Everything else (path, sensors, field) is `base`'s.
[[nodiscard]] std::vector<PopulationMember> draw_population(const SimSettings& base, std::size_t n,
                                                            std::uint64_t seed);

}  // namespace walkcompass::sim
