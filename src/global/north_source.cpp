// walkcompass — the table of north-source names and the interface's defaults (see
// global/north_source.hpp).
#include "walkcompass/global/north_source.hpp"

namespace walkcompass {

std::string_view to_string(NorthSource s) noexcept {
  for (const auto& n : kNorthSourceNames)
    if (n.source == s) return n.name;
  return {};
}

std::optional<NorthSource> north_source_from_string(std::string_view s) noexcept {
  for (const auto& n : kNorthSourceNames)
    if (n.name == s) return n.source;
  return std::nullopt;
}

std::optional<NorthSource> north_source_from_c_code(std::int32_t code) noexcept {
  for (const auto& n : kNorthSourceNames)
    if (n.c_code == code) return n.source;
  return std::nullopt;
}

void NorthFilter::update_step(double /*t*/, const Vec3& /*walk_level*/) {}
std::optional<double> NorthFilter::fix_age_s(double /*t*/) const { return 0.0; }
bool NorthFilter::records_own_readings() const noexcept { return false; }
void NorthFilter::record_to(std::vector<NorthMeasurement>* /*sink*/) {}

}  // namespace walkcompass
