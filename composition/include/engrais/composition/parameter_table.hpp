// One binding table per parameter struct: each entry ties a graph key to a member, with its
// range, unit and a one-line doc. The same table reads a component's block (every value checked
// at its own key, with the file and line of the graph), and documents it (engrais-host
// --describe, docs/parameters.md), so the reader, the checks and the reference cannot drift
// apart. Composition knows no algorithm: the tables live next to the components that adapt them.
#pragma once

#include <chrono>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "engrais/composition/clock.hpp"
#include "engrais/composition/parameters.hpp"

namespace engrais::composition {

// The values a number may take. Numbers must be finite unless `infinite` allows +-.inf.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  bool infinite = false;

  static Range any() { return {}; }
  static Range at_least(double v) { return {v, std::numeric_limits<double>::infinity()}; }
  static Range above(double v) { return {v, std::numeric_limits<double>::infinity(), true, false}; }
  static Range closed(double lo, double hi) { return {lo, hi}; }
  static Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }
  static Range closed_open(double lo, double hi) { return {lo, hi, false, true}; }
  static Range open(double lo, double hi) { return {lo, hi, true, true}; }
  Range allow_infinite() const {
    Range r = *this;
    r.infinite = true;
    return r;
  }

  bool contains(double v) const;
  std::string text() const;         // "> 0", ">= 1", "[0, 1]", "(0, 1]", "" for any
  std::string requirement() const;  // "must be positive", "must be in [0, 1]", ...
};

// One documented key (a dotted path from the component's block).
struct ParameterDoc {
  std::string key;
  std::string type;  // "number", "integer", "boolean", "string", "seconds", "one of: a, b", ...
  std::string default_value;
  std::string range;
  std::string unit;
  std::string doc;
};

// A component type's parameters, as --describe prints them.
struct ParameterSchema {
  std::string type;
  std::string summary;
  std::vector<ParameterDoc> rows;
  std::vector<std::string> notes;  // rules over several keys, layout of blocks
};

std::string render_text(const ParameterSchema& schema);
std::string render_markdown(const ParameterSchema& schema);
// A number as the schema shows it: the shortest text that reads back as the same double.
std::string format_number(double v);

// The key among `keys` that `message` names first (a whole word, '_' part of it), or "". An
// algorithm's own validation names the field it refuses; this reports it at that key.
std::string key_named_in(std::string_view message, const std::vector<std::string>& keys);

// The parameter schemas of the registered component types, for --describe.
class SchemaRegistry {
 public:
  using Describe = std::function<ParameterSchema()>;
  // The values a block resolves to (the schema's rows with the values read as defaults): what
  // a component will run with, and how tests see that a key reaches its field.
  using Effective = std::function<std::vector<ParameterDoc>(const Parameters&)>;
  static SchemaRegistry& global();
  bool add(std::string type, Describe describe, Effective effective);
  bool contains(std::string_view type) const;
  ParameterSchema describe(std::string_view type) const;  // throws std::out_of_range
  std::vector<ParameterDoc> effective(std::string_view type, const Parameters& block) const;
  std::vector<std::string> types() const;

 private:
  struct Entry {
    Describe describe;
    Effective effective;
  };
  std::map<std::string, Entry, std::less<>> entries_;
};

template <class S>
class ParameterTable {
 public:
  // Reads this entry's key from the block into the struct.
  using Reader = std::function<void(const Parameters&, S&)>;
  // Documents this entry (and a block's entries) given the defaults, under a key prefix.
  using Documenter = std::function<void(const S&, const std::string&, std::vector<ParameterDoc>&)>;

  struct Entry {
    std::string key;  // empty for an included table
    Reader read;
    Documenter document;
    std::function<std::vector<std::string>(const std::string&)> notes;  // a block's rules
  };

  // --- entries on a member, or on a field reached by an accessor (nested structs) ---
  template <class M>
  ParameterTable& number(std::string key, M member, Range range, std::string unit,
                         std::string doc) {
    auto at = accessor<double>(member);
    Entry e;
    e.key = key;
    e.read = [key, at, range](const Parameters& p, S& s) {
      double& v = at(s);
      v = p.get<double>(key, v);
      check_range(p, key, v, range);
    };
    e.document = [key, at, range, unit, doc](const S& d, const std::string& prefix,
                                             std::vector<ParameterDoc>& out) {
      out.push_back(
          {prefix + key, "number", format_number(at(const_cast<S&>(d))), range.text(), unit, doc});
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  // int, std::size_t and the other integer members; a size_t rejects a negative value.
  template <class I, class M>
  ParameterTable& integer(std::string key, M member, Range range, std::string unit,
                          std::string doc) {
    static_assert(std::is_integral_v<I> && !std::is_same_v<I, bool>);
    auto at = accessor<I>(member);
    Entry e;
    e.key = key;
    e.read = [key, at, range](const Parameters& p, S& s) {
      I& v = at(s);
      if constexpr (std::is_unsigned_v<I>) {
        const auto got = p.get<std::uint64_t>(key, static_cast<std::uint64_t>(v));
        check_range(p, key, static_cast<double>(got), range);
        check_fits<I>(p, key, got);
        v = static_cast<I>(got);
      } else {
        const auto got = p.get<std::int64_t>(key, static_cast<std::int64_t>(v));
        check_range(p, key, static_cast<double>(got), range);
        check_fits<I>(p, key, got);
        v = static_cast<I>(got);
      }
    };
    e.document = [key, at, range, unit, doc](const S& d, const std::string& prefix,
                                             std::vector<ParameterDoc>& out) {
      out.push_back({prefix + key, std::is_unsigned_v<I> ? "count" : "integer",
                     std::to_string(at(const_cast<S&>(d))), range.text(), unit, doc});
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  template <class M>
  ParameterTable& flag(std::string key, M member, std::string doc) {
    auto at = accessor<bool>(member);
    Entry e;
    e.key = key;
    e.read = [key, at](const Parameters& p, S& s) {
      bool& v = at(s);
      v = p.get<bool>(key, v);
    };
    e.document = [key, at, doc](const S& d, const std::string& prefix,
                                std::vector<ParameterDoc>& out) {
      out.push_back(
          {prefix + key, "boolean", at(const_cast<S&>(d)) ? "true" : "false", "", "", doc});
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  template <class M>
  ParameterTable& text(std::string key, M member, std::string doc) {
    auto at = accessor<std::string>(member);
    Entry e;
    e.key = key;
    e.read = [key, at](const Parameters& p, S& s) {
      std::string& v = at(s);
      v = p.get<std::string>(key, v);
    };
    e.document = [key, at, doc](const S& d, const std::string& prefix,
                                std::vector<ParameterDoc>& out) {
      const std::string& v = at(const_cast<S&>(d));
      out.push_back({prefix + key, "string", v.empty() ? "(none)" : "'" + v + "'", "", "", doc});
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  // A list of strings ("[a, b]"): topics, state names.
  template <class M>
  ParameterTable& texts(std::string key, M member, std::string doc) {
    auto at = accessor<std::vector<std::string>>(member);
    Entry e;
    e.key = key;
    e.read = [key, at](const Parameters& p, S& s) {
      std::vector<std::string>& v = at(s);
      v = p.get<std::vector<std::string>>(key, v);
    };
    e.document = [key, at, doc](const S& d, const std::string& prefix,
                                std::vector<ParameterDoc>& out) {
      std::string list;
      for (const auto& item : at(const_cast<S&>(d))) list += (list.empty() ? "" : ", ") + item;
      out.push_back({prefix + key, "list of strings", "[" + list + "]", "", "", doc});
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  // A value from a closed list of names: an enum, or a string member.
  template <class E, class M>
  ParameterTable& choice(std::string key, M member, std::vector<std::pair<std::string, E>> names,
                         std::string doc) {
    auto at = accessor<E>(member);
    std::string list;
    for (const auto& [name, value] : names) list += (list.empty() ? "" : ", ") + name;
    const auto name_of = [names](const E& v) {
      for (const auto& [name, value] : names) {
        if (value == v) return name;
      }
      return std::string("?");
    };
    Entry e;
    e.key = key;
    e.read = [key, at, names, list, name_of](const Parameters& p, S& s) {
      E& v = at(s);
      const auto got = p.get<std::string>(key, name_of(v));
      for (const auto& [name, value] : names) {
        if (name == got) {
          v = value;
          return;
        }
      }
      p.fail(key, "must be one of " + list + ", got '" + got + "'");
    };
    e.document = [key, at, list, name_of, doc](const S& d, const std::string& prefix,
                                               std::vector<ParameterDoc>& out) {
      out.push_back({prefix + key, "one of: " + list, name_of(at(const_cast<S&>(d))), "", "", doc});
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  // A std::chrono duration given in seconds: positive, finite, at most `max_seconds`.
  template <class D, class M>
  ParameterTable& seconds(std::string key, M member, double max_seconds, std::string doc) {
    auto at = accessor<D>(member);
    Entry e;
    e.key = key;
    e.read = [key, at, max_seconds](const Parameters& p, S& s) {
      D& v = at(s);
      const double got = p.get_seconds(key, std::chrono::duration<double>(v).count(), max_seconds);
      v = std::chrono::duration_cast<D>(from_seconds(got));
    };
    e.document = [key, at, max_seconds, doc](const S& d, const std::string& prefix,
                                             std::vector<ParameterDoc>& out) {
      out.push_back({prefix + key, "seconds",
                     format_number(std::chrono::duration<double>(at(const_cast<S&>(d))).count()),
                     Range::open_closed(0.0, max_seconds).text(), "s", doc});
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  // A duration kept as a double of seconds, read as seconds() reads one.
  template <class M>
  ParameterTable& seconds_number(std::string key, M member, double max_seconds, std::string doc) {
    auto at = accessor<double>(member);
    Entry e;
    e.key = key;
    e.read = [key, at, max_seconds](const Parameters& p, S& s) {
      double& v = at(s);
      v = p.get_seconds(key, v, max_seconds);
    };
    e.document = [key, at, max_seconds, doc](const S& d, const std::string& prefix,
                                             std::vector<ParameterDoc>& out) {
      out.push_back({prefix + key, "seconds", format_number(at(const_cast<S&>(d))),
                     Range::open_closed(0.0, max_seconds).text(), "s", doc});
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  // A nested block ("corridor: {...}") read by its own table into a member (or, with an
  // accessor returning the struct itself, into the same struct).
  template <class C, class M>
  ParameterTable& block(std::string key, M member, ParameterTable<C> table, std::string doc) {
    auto at = accessor<C>(member);
    auto shared = std::make_shared<const ParameterTable<C>>(std::move(table));
    Entry e;
    e.key = key;
    e.read = [key, at, shared](const Parameters& p, S& s) { shared->read(p.child(key), at(s)); };
    e.document = [key, at, shared, doc](const S& d, const std::string& prefix,
                                        std::vector<ParameterDoc>& out) {
      if (!doc.empty()) out.push_back({prefix + key, "block", "", "", "", doc});
      shared->document(at(const_cast<S&>(d)), prefix + key + ".", out);
    };
    e.notes = [key, shared](const std::string& prefix) {
      return shared->rule_notes(prefix + key + ".");
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  // Another table's keys in this same block, read into a member (a struct the component wraps).
  template <class C, class M>
  ParameterTable& include(M member, ParameterTable<C> table) {
    auto at = accessor<C>(member);
    auto shared = std::make_shared<const ParameterTable<C>>(std::move(table));
    Entry e;
    e.read = [at, shared](const Parameters& p, S& s) { shared->read(p, at(s)); };
    e.document = [at, shared](const S& d, const std::string& prefix,
                              std::vector<ParameterDoc>& out) {
      shared->document(at(const_cast<S&>(d)), prefix, out);
    };
    e.notes = [shared](const std::string& prefix) { return shared->rule_notes(prefix); };
    entries_.push_back(std::move(e));
    return *this;
  }

  // Anything else: the entry reads itself and says how it is documented; `value`, when
  // given, shows the struct's value in place of doc.default_value.
  ParameterTable& custom(std::string key, Reader read, ParameterDoc doc,
                         std::function<std::string(const S&)> value = {}) {
    Entry e;
    e.key = key;
    e.read = std::move(read);
    e.document = [doc, value](const S& d, const std::string& prefix,
                              std::vector<ParameterDoc>& out) {
      ParameterDoc row = doc;
      row.key = prefix + row.key;
      if (value) row.default_value = value(d);
      out.push_back(std::move(row));
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  // Marks the last entry required: the block must give it (its default is then not used).
  ParameterTable& required() {
    Entry& e = entries_.back();
    const std::string key = e.key;
    Reader inner = e.read;
    e.read = [key, inner](const Parameters& p, S& s) {
      (void)p.require<std::string>(key);  // absent or empty: an error at the block
      inner(p, s);
    };
    Documenter doc = e.document;
    e.document = [doc](const S& d, const std::string& prefix, std::vector<ParameterDoc>& out) {
      const std::size_t first = out.size();
      doc(d, prefix, out);
      if (out.size() > first) out[first].default_value = "required";
    };
    return *this;
  }

  // A rule over several fields, checked once they are read; a failure is reported at `key`.
  ParameterTable& rule(std::string key, std::function<bool(const S&)> ok, std::string what) {
    rules_.push_back({std::move(key), std::move(ok), std::move(what)});
    return *this;
  }

  // The algorithm's own validation (throws std::invalid_argument); its message is reported at
  // the key it names first, or at `fallback_key` when it names none (an algorithm's field that
  // the graph gives under another name, such as seconds for nanoseconds).
  ParameterTable& validator(std::function<void(const S&)> validate, std::string fallback_key) {
    validators_.push_back({std::move(validate), std::move(fallback_key)});
    return *this;
  }

  // Reads every entry of the table from `p` into `s` (absent keys keep s's values), then the
  // rules and validators. Keys in `p` that no entry reads stay unused: the host's
  // check_all_used() reports them.
  void read(const Parameters& p, S& s) const {
    read_if(p, s, [](std::string_view) { return true; });
  }
  S read(const Parameters& p) const {
    S s{};
    read(p, s);
    return s;
  }
  // Only the entries whose key `select` accepts, and no rule or validator (see check()).
  template <class Select>
  void read_entries(const Parameters& p, S& s, const Select& select) const {
    for (const auto& e : entries_) {
      if (select(e.key)) e.read(p, s);
    }
  }
  template <class Select>
  void read_if(const Parameters& p, S& s, const Select& select) const {
    read_entries(p, s, select);
    check(p, s);
  }
  // The rules and validators on a struct already read; failures are reported in `p`.
  void check(const Parameters& p, const S& s) const {
    for (const auto& r : rules_) {
      if (!r.ok(s)) p.fail(r.key, r.what);
    }
    for (const auto& v : validators_) {
      try {
        v.validate(s);
      } catch (const std::invalid_argument& e) {
        const std::string key = key_named_in(e.what(), keys());
        p.fail(key.empty() ? v.fallback_key : key, e.what());
      }
    }
  }

  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (const auto& e : entries_) {
      if (!e.key.empty()) out.push_back(e.key);
    }
    return out;
  }
  const std::vector<Entry>& entries() const { return entries_; }

  void document(const S& defaults, const std::string& prefix,
                std::vector<ParameterDoc>& out) const {
    for (const auto& e : entries_) e.document(defaults, prefix, out);
  }
  std::vector<ParameterDoc> describe(const S& defaults = S{}) const {
    std::vector<ParameterDoc> out;
    document(defaults, "", out);
    return out;
  }
  // The rules over several keys, this table's and its blocks', as "key: what".
  std::vector<std::string> rule_notes(const std::string& prefix = "") const {
    std::vector<std::string> out;
    for (const auto& r : rules_) out.push_back(prefix + r.key + ": " + r.what);
    for (const auto& e : entries_) {
      if (!e.notes) continue;
      for (auto& n : e.notes(prefix)) out.push_back(std::move(n));
    }
    return out;
  }

 private:
  struct Rule {
    std::string key;
    std::function<bool(const S&)> ok;
    std::string what;
  };

  // A member pointer or a callable S& -> T&, as one callable.
  template <class T, class M>
  static std::function<T&(S&)> accessor(M member) {
    if constexpr (std::is_member_object_pointer_v<M>) {
      return [member](S& s) -> T& { return s.*member; };
    } else {
      return [member](S& s) -> T& { return member(s); };
    }
  }

  static void check_range(const Parameters& p, const std::string& key, double v,
                          const Range& range) {
    if (!range.contains(v)) p.fail(key, range.requirement() + " (got " + format_number(v) + ")");
  }

  template <class I, class V>
  static void check_fits(const Parameters& p, const std::string& key, V v) {
    if (!std::in_range<I>(v))
      p.fail(key, "out of range for its type (got " + std::to_string(v) + ")");
  }

  std::vector<Entry> entries_;
  std::vector<Rule> rules_;
  struct Validator {
    std::function<void(const S&)> validate;
    std::string fallback_key;
  };
  std::vector<Validator> validators_;
};

// A table's schema: its rows with the defaults of `defaults`, and its rules.
template <class S>
ParameterSchema schema_of(const ParameterTable<S>& table, const S& defaults = S{}) {
  ParameterSchema schema;
  schema.rows = table.describe(defaults);
  schema.notes = table.rule_notes();
  return schema;
}

// The rows of `table` with the values `block` gives (see SchemaRegistry::Effective).
template <class S>
std::vector<ParameterDoc> effective_of(const ParameterTable<S>& table, const Parameters& block) {
  return table.describe(table.read(block));
}

}  // namespace engrais::composition

#define ENGRAIS_PARAMETERS_CONCAT_INNER(a, b) a##b
#define ENGRAIS_PARAMETERS_CONCAT(a, b) ENGRAIS_PARAMETERS_CONCAT_INNER(a, b)

// Registers a component type's parameter schema for engrais-host --describe: a function
// returning its ParameterSchema, and one giving the values a block resolves to.
#define ENGRAIS_REGISTER_PARAMETERS(TypeName, DescribeFunction, EffectiveFunction)       \
  namespace {                                                                            \
  [[maybe_unused]] const bool ENGRAIS_PARAMETERS_CONCAT(engrais_parameters_, __LINE__) = \
      ::engrais::composition::SchemaRegistry::global().add(TypeName, DescribeFunction,   \
                                                           EffectiveFunction);           \
  }
