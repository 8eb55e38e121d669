#include "engrais/findlines/line_extractor.hpp"

#include <array>
#include <stdexcept>
#include <string>

#include "engine.hpp"
#include "pcl_ransac_extractor.hpp"

namespace engrais::findlines {
namespace {

using detail::Selection;
using detail::Variant;

// One row per method of docs/design/findlines.md (sections 3-6).
constexpr std::array<Variant, 6> kVariants{{
    // Section 3: raw points, fresh models each call, floor(N/6) candidates, ratio erase, ends when
    // the
    // energy stops decreasing.
    {"pearl", false, false, false, false, false, Selection::kEnergyRatio, true},
    // Section 4: pearl that remembers its lines and values parallel ones.
    {"ruby", false, true, false, false, false, Selection::kEnergyRatioParallel, true},
    // Section 5: population of 40, fitness (equation (4)) keeps the best.
    {"ruby-genetic", false, true, true, false, false, Selection::kFitness},
    // Section 6.1: the same on centre-of-mass clusters.
    {"rgop", true, true, true, false, false, Selection::kFitness},
    // Section 6.2: candidates seeded from one side of the robot only.
    {"rgoppn", true, true, true, true, false, Selection::kFitness},
    // Section 6.3: and points are never consumed (a point may belong to several lines).
    {"rgoppni", true, true, true, true, true, Selection::kFitness},
}};

constexpr std::string_view kPclRansac = "pcl-ransac";

#ifdef ENGRAIS_FINDLINES_HAVE_PCL
constexpr std::array<std::string_view, 7> kNames{
    kVariants[0].name, kVariants[1].name, kVariants[2].name, kVariants[3].name,
    kVariants[4].name, kVariants[5].name, kPclRansac};
#else
constexpr std::array<std::string_view, 6> kNames{kVariants[0].name, kVariants[1].name,
                                                 kVariants[2].name, kVariants[3].name,
                                                 kVariants[4].name, kVariants[5].name};
#endif

class EngineExtractor final : public LineExtractor {
 public:
  EngineExtractor(const Variant& variant, const Params& params, std::uint64_t seed)
      : name_(variant.name), engine_(variant, params, seed) {}

  std::string_view name() const override { return name_; }
  Result extract(std::span<const geometry::Point2> points) override { return engine_.run(points); }
  void reset() override { engine_.reset(); }

 private:
  std::string_view name_;
  detail::Engine engine_;
};

}  // namespace

bool pcl_ransac_available() {
#ifdef ENGRAIS_FINDLINES_HAVE_PCL
  return true;
#else
  return false;
#endif
}

std::span<const std::string_view> algorithm_names() {
  return kNames;
}

std::unique_ptr<LineExtractor> make_line_extractor(std::string_view name, const Params& params,
                                                   std::uint64_t seed) {
  for (const auto& v : kVariants) {
    if (v.name == name) return std::make_unique<EngineExtractor>(v, params, seed);
  }
  if (name == kPclRansac) {
#ifdef ENGRAIS_FINDLINES_HAVE_PCL
    return detail::make_pcl_ransac(params, seed);
#else
    throw std::invalid_argument(
        "findlines: 'pcl-ransac' is not in this build: PCL (libpcl-dev) was not found when it "
        "was configured (scripts/install-deps.sh installs it)");
#endif
  }
  std::string known;
  for (const auto n : kNames) known += (known.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument("findlines: unknown algorithm '" + std::string(name) +
                              "' (known: " + known + ")");
}

}  // namespace engrais::findlines
