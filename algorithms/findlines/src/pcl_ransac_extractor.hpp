// The "pcl-ransac" extractor, built only when PCL was found. Internal.
#pragma once

#include <cstdint>
#include <memory>

#include "engrais/findlines/line_extractor.hpp"

namespace engrais::findlines::detail {

// Validates params (the shared fields and params.pcl_ransac).
std::unique_ptr<LineExtractor> make_pcl_ransac(const Params& params, std::uint64_t seed);

}  // namespace engrais::findlines::detail
