#include "engrais/composition/parameter_table.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace engrais::composition {

std::string format_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char text[64];
  if (v == std::floor(v) && std::abs(v) < 1e15) {
    std::snprintf(text, sizeof text, "%.0f", v);
    return text;
  }
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  return text;
}

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  if (!infinite && !std::isfinite(v)) return false;
  if (min_open ? !(v > min) : !(v >= min)) return false;
  if (max_open ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string Range::text() const {
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (has_min && has_max) {
    return std::string(min_open ? "(" : "[") + format_number(min) + ", " + format_number(max) +
           (max_open ? ")" : "]");
  }
  if (has_min) return std::string(min_open ? "> " : ">= ") + format_number(min);
  if (has_max) return std::string(max_open ? "< " : "<= ") + format_number(max);
  return "";
}

std::string Range::requirement() const {
  const std::string t = text();
  if (t.empty()) return "must be finite";
  if (t == "> 0") return "must be positive";
  if (t.front() == '[' || t.front() == '(') return "must be in " + t;
  return "must be " + t;
}

std::string key_named_in(std::string_view message, const std::vector<std::string>& keys) {
  const auto word = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  };
  std::string best;
  std::size_t best_at = std::string_view::npos;
  for (const auto& key : keys) {
    if (key.empty()) continue;
    for (std::size_t at = message.find(key); at != std::string_view::npos;
         at = message.find(key, at + 1)) {
      const std::size_t end = at + key.size();
      if ((at > 0 && word(message[at - 1])) || (end < message.size() && word(message[end])))
        continue;
      if (at < best_at) {
        best_at = at;
        best = key;
      }
      break;
    }
  }
  return best;
}

namespace {

std::string cell(const std::string& text) {
  std::string out;
  for (const char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

std::string render_text(const ParameterSchema& schema) {
  std::ostringstream out;
  out << schema.type;
  if (!schema.summary.empty()) out << ": " << schema.summary;
  out << '\n';
  if (schema.rows.empty()) out << "  (no parameters)\n";
  std::size_t width = 0;
  for (const auto& r : schema.rows) width = std::max(width, r.key.size());
  for (const auto& r : schema.rows) {
    out << "  " << r.key << std::string(width - r.key.size() + 2, ' ') << r.type;
    if (!r.default_value.empty()) out << " = " << r.default_value;
    if (!r.unit.empty()) out << " " << r.unit;
    if (!r.range.empty()) out << ", " << r.range;
    out << '\n';
    if (!r.doc.empty()) out << "  " << std::string(width + 2, ' ') << r.doc << '\n';
  }
  for (const auto& n : schema.notes) out << "  rule: " << n << '\n';
  return out.str();
}

std::string render_markdown(const ParameterSchema& schema) {
  std::ostringstream out;
  out << "## " << schema.type << "\n\n";
  if (!schema.summary.empty()) out << schema.summary << "\n\n";
  if (schema.rows.empty()) {
    out << "No parameters.\n";
  } else {
    out << "| key | type | default | range | unit | description |\n";
    out << "| --- | --- | --- | --- | --- | --- |\n";
    for (const auto& r : schema.rows) {
      out << "| `" << r.key << "` | " << cell(r.type) << " | " << cell(r.default_value) << " | "
          << cell(r.range) << " | " << cell(r.unit) << " | " << cell(r.doc) << " |\n";
    }
  }
  if (!schema.notes.empty()) {
    out << '\n';
    for (const auto& n : schema.notes) out << "- " << n << '\n';
  }
  return out.str();
}

SchemaRegistry& SchemaRegistry::global() {
  static SchemaRegistry registry;
  return registry;
}

bool SchemaRegistry::add(std::string type, Describe describe, Effective effective) {
  entries_[std::move(type)] = Entry{std::move(describe), std::move(effective)};
  return true;
}

bool SchemaRegistry::contains(std::string_view type) const {
  return entries_.find(type) != entries_.end();
}

ParameterSchema SchemaRegistry::describe(std::string_view type) const {
  const auto it = entries_.find(type);
  if (it == entries_.end())
    throw std::out_of_range("no parameter schema for '" + std::string(type) + "'");
  ParameterSchema schema = it->second.describe();
  schema.type = std::string(type);
  return schema;
}

std::vector<ParameterDoc> SchemaRegistry::effective(std::string_view type,
                                                    const Parameters& block) const {
  const auto it = entries_.find(type);
  if (it == entries_.end())
    throw std::out_of_range("no parameter schema for '" + std::string(type) + "'");
  return it->second.effective(block);
}

std::vector<std::string> SchemaRegistry::types() const {
  std::vector<std::string> out;
  for (const auto& [type, entry] : entries_) out.push_back(type);
  return out;
}

}  // namespace engrais::composition
