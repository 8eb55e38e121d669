// The ENGRAIS technical document's section 5.2 results, copied as printed, to set next to ours.
#pragma once

#include <optional>
#include <string_view>

namespace engrais::experiments {

enum class PaperTable {
  kSuccess,       // fraction of the 5 runs (the paper prints percent)
  kMse,           // m^2
  kPoints,        // average input points per findlines call, first 500 calls
  kTimeMs,        // average findlines time, ms, first 500 calls
  kTimePer100Ms,  // ms per 100 input points
};

// `algorithm` as engrais names it (pearl, ruby, ruby-genetic, rgop, rgoppn, rgoppni); `field`
// engrais1..engrais4 or "average" for the paper's last column. nullopt for anything else.
std::optional<double> paper_value(PaperTable table, std::string_view algorithm,
                                  std::string_view field);

// The paper's row label (Pearl, Ruby, RG, RGOP, ...) or the name itself.
std::string_view paper_label(std::string_view algorithm);

}  // namespace engrais::experiments
