// walkcompass — private: the CSV reader driven by a user's column map (docs/formats.md).
#pragma once

#include <string>

#include "common.hpp"

namespace walkcompass::io::readers {

/// Reads `file` as a CSV file (separator from its first line: ';', tab, else ',') whose columns
/// `map` names; units converted, the clock made to start at the first sample.
[[nodiscard]] Trace read_generic_csv(const std::string& file, const ColumnMap& map,
                                     ReadReport& report, const RowPolicy& rows);

}  // namespace walkcompass::io::readers
