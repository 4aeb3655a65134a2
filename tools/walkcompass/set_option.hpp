// The --set option of the commands that run the estimator: any fitted estimator constant by its
// member path (validate.hpp's names), for scripts/lowo.sh's leave-one-walker-out fits
// (docs/research/constants-local.md, "Leave-one-walker-out").
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "walkcompass/settings.hpp"

namespace walkcompass::cli {

/// Sets one member of `s` from "PATH=VALUE" (e.g. "local.trim_deg=20", "local.relevel_stride=0").
/// Throws UsageError for an unknown path or a value that is not a number; the range is checked
/// afterwards by validate() like every other option.
void apply_set(EstimatorSettings& s, std::string_view assignment);

/// The member paths --set accepts, for its help text.
[[nodiscard]] std::vector<std::string_view> settable_paths();

}  // namespace walkcompass::cli
