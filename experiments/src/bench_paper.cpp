#include "engrais/experiments/bench_paper.hpp"

#include <array>
#include <cmath>

namespace engrais::experiments {

namespace {

constexpr std::array<std::string_view, 6> kAlgorithms{"pearl", "ruby",   "ruby-genetic",
                                                      "rgop",  "rgoppn", "rgoppni"};
constexpr std::array<std::string_view, 6> kLabels{"Pearl", "Ruby",   "RG",
                                                  "RGOP",  "RGOPPN", "RGOPPNI"};
constexpr std::array<std::string_view, 5> kColumns{"engrais1", "engrais2", "engrais3", "engrais4",
                                                   "average"};
using Table = std::array<std::array<double, 5>, 6>;

// Section 5.2, as printed (columns Engrais, Engrais2, Engrais3, Engrais4, Average).
constexpr Table kSuccess{{{1.00, 0.60, 1.00, 0.60, 0.80},
                          {0.80, 0.80, 1.00, 0.20, 0.75},
                          {0.80, 0.80, 0.40, 0.00, 0.50},
                          {1.00, 1.00, 1.00, 1.00, 1.00},
                          {1.00, 1.00, 1.00, 0.80, 0.95},
                          {1.00, 1.00, 1.00, 0.00, 0.75}}};
// RGOPPNI's average is printed 0.2 although its row averages 1.5E-2; copied as printed.
constexpr Table kMse{{{5.93e-5, 3e-3, 1.3e-4, 2.3e-3, 1.3e-3},
                      {2.9e-3, 3.6e-4, 1.2e-4, 5.5e-3, 2.2e-3},
                      {8.7e-3, 3.1e-3, 8.9e-5, 9.64e-3, 5.3e-3},
                      {6.46e-5, 4.3e-4, 6.66e-5, 7.5e-4, 3.2e-4},
                      {3e-4, 7e-4, 1.4e-4, 2.24e-3, 8.4e-4},
                      {6.7e-5, 3.1e-4, 2.6e-4, 6e-2, 0.2}}};
constexpr Table kPoints{{{90.8, 179.35, 122.79, 120.29, 128.3},
                         {91, 179.3, 122.54, 120.36, 128.3},
                         {91.16, 178.1, 124.53, 120, 128.4},
                         {40.1, 73.12, 54.18, 47.16, 53.64},
                         {40, 73.15, 54.19, 47.12, 53.61},
                         {40.08, 73.96, 54.19, 47.17, 53.85}}};
constexpr Table kTimeMs{{{4.09, 20.89, 9.06, 9.27, 10.82},
                         {4.14, 21.15, 9.39, 9.61, 11.07},
                         {5.25, 8.12, 6.56, 6.11, 6.51},
                         {2.35, 3.44, 2.9, 2.7, 2.84},
                         {1.58, 3.57, 2.8, 2.37, 2.58},
                         {3.3, 6.37, 4.42, 4.05, 4.5}}};
constexpr Table kTimePer100{{{4.5, 11.64, 7.37, 7.7, 7.8},
                             {4.54, 11.79, 7.66, 7.98, 7.99},
                             {5.75, 4.55, 5.26, 5.09, 5.11},
                             {5.86, 4.7, 5.35, 5.7, 5.4},
                             {3.95, 4.88, 5.16, 5.02, 4.75},
                             {8.2, 8.61, 8.15, 8.58, 8.38}}};

template <std::size_t N>
std::optional<std::size_t> find(const std::array<std::string_view, N>& names,
                                std::string_view name) {
  for (std::size_t i = 0; i < N; ++i)
    if (names[i] == name) return i;
  return std::nullopt;
}

}  // namespace

std::optional<double> paper_value(PaperTable table, std::string_view algorithm,
                                  std::string_view field) {
  const auto row = find(kAlgorithms, algorithm);
  const auto col = find(kColumns, field);
  if (!row || !col) return std::nullopt;
  switch (table) {
    case PaperTable::kSuccess:
      return kSuccess[*row][*col];
    case PaperTable::kMse:
      return kMse[*row][*col];
    case PaperTable::kPoints:
      return kPoints[*row][*col];
    case PaperTable::kTimeMs:
      return kTimeMs[*row][*col];
    case PaperTable::kTimePer100Ms:
      return kTimePer100[*row][*col];
  }
  return std::nullopt;
}

std::string_view paper_label(std::string_view algorithm) {
  const auto row = find(kAlgorithms, algorithm);
  return row ? kLabels[*row] : algorithm;
}

}  // namespace engrais::experiments
