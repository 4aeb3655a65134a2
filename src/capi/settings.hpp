// walkcompass — private: the C API's settings (wc_settings, include/walkcompass/walkcompass.h)
// checked and mapped onto walkcompass::EstimatorSettings. Used by wc_create and by the fuzz target
// of the streaming core (fuzz/fuzz_estimator.cpp), which runs a C++ Estimator beside a C handle.
#pragma once

#include <string>

#include "walkcompass/estimator.hpp"
#include "walkcompass/walkcompass.h"

namespace walkcompass::capi {

/// Checks the C settings and maps them onto `s` (reset to the defaults first). On failure returns
/// false and `why` says which field is wrong (the message wc_create reports).
[[nodiscard]] bool to_estimator_settings(const wc_settings& c, EstimatorSettings& s, std::string& why);

}  // namespace walkcompass::capi
