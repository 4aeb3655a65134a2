// walkcompass Python package — the CLI's estimator options by name (settings.hpp).
#include "settings.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <sstream>

#include "walkcompass/geomag/decimal_year.hpp"
#include "walkcompass/global/batch.hpp"
#include "walkcompass/global/north_source.hpp"
#include "walkcompass/validate.hpp"

namespace walkcompass::python {

namespace {

std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

std::string text_of(const std::string& name, const SettingValue& v) {
  if (v.kind != SettingValue::Kind::text) throw SettingError(name, "must be a string");
  return v.text;
}

std::string one_of(const std::string& name, const SettingValue& v,
                   const std::vector<std::string>& allowed) {
  const std::string s = text_of(name, v);
  for (const auto& a : allowed)
    if (s == a) return s;
  throw SettingError(name, "'" + s + "' is not one of " + join(allowed));
}

// A number within the range validate() gives the setting at `path` (validate.hpp: the one check
// the C API and the command line use too); `scale` turns the Python unit into the setting's.
double number_in(const std::string& name, const SettingValue& v, std::string_view path,
                 double scale = 1.0) {
  if (v.kind != SettingValue::Kind::number) throw SettingError(name, "must be a number");
  const auto range = setting_range(path);
  if (range && !range->contains(v.number * scale)) {
    std::ostringstream os;
    os << v.number << " is outside " << range->text();
    if (scale != 1.0) os << " (x " << scale << ")";
    throw SettingError(name, os.str());
  }
  if (!std::isfinite(v.number)) throw SettingError(name, "must be finite");
  return v.number;
}

std::vector<std::string> north_names() {
  std::vector<std::string> names;
  for (const auto& n : kNorthSourceNames) names.emplace_back(n.name);
  return names;
}

bool flag_of(const std::string& name, const SettingValue& v) {
  if (v.kind != SettingValue::Kind::flag) throw SettingError(name, "must be True or False");
  return v.flag;
}

using Setter = std::function<void(RunOptions&, const std::string&, const SettingValue&)>;

// The CLI's estimator options by name; every range is validate()'s (validate.hpp).
const std::vector<std::pair<std::string, Setter>>& setters() {
  static const std::vector<std::pair<std::string, Setter>> table = {
      {"method", [](RunOptions& o, const std::string& n, const SettingValue& v) {
         o.method = one_of(n, v, {"hwa", "paper"});
       }},
      {"placement", [](RunOptions& o, const std::string& n, const SettingValue& v) {
         o.placement = one_of(n, v, {"auto", "palm", "pocket", "swing", "ear", "meta"});
       }},
      {"palm_axis_prior", [](RunOptions& o, const std::string& n, const SettingValue& v) {
         o.palm_axis_prior = number_in(n, v, "local.palm_axis_prior");
       }},
      {"palm_turn_lead", [](RunOptions& o, const std::string& n, const SettingValue& v) {
         o.palm_turn_lead = number_in(n, v, "local.palm_turn_lead");
       }},
      {"anchor", [](RunOptions& o, const std::string& n, const SettingValue& v) {
         o.anchor = one_of(n, v, {"auto", "gravity", "sum"});
       }},
      {"north", [](RunOptions& o, const std::string& n, const SettingValue& v) {
         o.north = one_of(n, v, north_names());
       }},
      {"imt_clean_field", [](RunOptions& o, const std::string& n, const SettingValue& v) {
         o.imt_clean_field_ut = number_in(n, v, "global.imt_clean_field_ut");
       }},
      {"north_spread", [](RunOptions& o, const std::string& n, const SettingValue& v) {
         o.north_spread_ut = number_in(n, v, "global.robust.spread_scale_ut");
       }},
      {"smooth", [](RunOptions& o, const std::string& n, const SettingValue& v) {
         o.smooth = flag_of(n, v);
       }},
      {"lat", [](RunOptions& o, const std::string& n, const SettingValue& v) {
         o.lat_deg = number_in(n, v, "site.lat_deg");
       }},
      {"lon", [](RunOptions& o, const std::string& n, const SettingValue& v) {
         o.lon_deg = number_in(n, v, "site.lon_deg");
       }},
      {"alt_km", [](RunOptions& o, const std::string& n, const SettingValue& v) {
         o.alt_km = number_in(n, v, "site.alt_m", 1000.0);
       }},
      {"date", [](RunOptions& o, const std::string& n, const SettingValue& v) {
         const std::string d = v.kind == SettingValue::Kind::number
                                   ? [&] { std::ostringstream os; os.precision(17); os << v.number; return os.str(); }()
                                   : text_of(n, v);
         const auto year = geomag::parse_decimal_year(d);
         if (!year) throw SettingError(n, "'" + d + "' is neither a decimal year nor YYYY-MM-DD");
         number_in(n, SettingValue{.kind = SettingValue::Kind::number, .number = *year},
                   "site.date_year");
         o.date = d;
       }},
      {"strict", [](RunOptions& o, const std::string& n, const SettingValue& v) {
         o.strict = flag_of(n, v);
       }},
      {"columns", [](RunOptions& o, const std::string& n, const SettingValue& v) {
         const std::string spec = text_of(n, v);
         try {
           o.columns = io::parse_column_map(spec);
         } catch (const std::exception& e) {
           throw SettingError(n, e.what());
         }
       }},
  };
  return table;
}

}  // namespace

std::vector<std::string> setting_names() {
  std::vector<std::string> names;
  for (const auto& [name, set] : setters()) names.push_back(name);
  return names;
}

RunOptions parse_options(const std::vector<std::pair<std::string, SettingValue>>& kv) {
  RunOptions o;
  for (const auto& [name, value] : kv) {
    bool known = false;
    for (const auto& [n, set] : setters()) {
      if (n != name) continue;
      set(o, name, value);
      known = true;
      break;
    }
    if (!known) throw SettingError(name, "unknown setting (known: " + join(setting_names()) + ")");
  }
  if (o.lat_deg.has_value() != o.lon_deg.has_value())
    throw SettingError(o.lat_deg ? "lon" : "lat", "lat and lon go together");
  return o;
}

EstimatorSettings make_settings(const RunOptions& o, const TraceMeta& meta) {
  EstimatorSettings s;
  if (auto src = north_source_from_string(o.north)) s.global.source = *src;
  s.global.imt_clean_field_ut = o.imt_clean_field_ut;
  s.global.robust.spread_scale_ut = o.north_spread_ut;
  TraceMeta site = meta;
  if (o.lat_deg && o.lon_deg)
    site.location = GeoLocation{*o.lat_deg, *o.lon_deg, o.alt_km.value_or(0.0) * 1000.0};
  if (!o.date.empty()) site.date_year = geomag::parse_decimal_year(o.date);
  s.global = settings_for_site(site, s.global);
  s.local.method = o.method == "paper" ? LdeMethod::paper : LdeMethod::hwa;
  if (o.placement == "meta")
    s.placement.forced = meta.placement;
  else if (o.placement != "auto")
    s.placement.forced = placement_from_string(o.placement);
  s.local.palm_axis_prior = o.palm_axis_prior;
  s.local.palm_turn_lead = o.palm_turn_lead;
  if (o.anchor != "auto") {
    s.steps.force_anchor = true;
    s.steps.sum_of_axes = o.anchor == "sum";
  }
  // The one check of every setting (validate.hpp), as the C API and the command line make it.
  if (const auto errors = validate(s); !errors.empty())
    throw SettingError(errors.front().setting, errors.front().message());
  return s;
}

}  // namespace walkcompass::python
