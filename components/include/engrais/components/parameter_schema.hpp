// Registers a component type's parameter table for engrais-host --describe: its schema (the
// table's rows and rules, and any keys read outside the table, such as diagnostics_period) and
// the values a block resolves to.
#pragma once

#include <string>
#include <vector>

#include "engrais/composition/parameter_table.hpp"

namespace engrais::components {

template <class S>
bool register_parameters(std::string type, const composition::ParameterTable<S>& (*table)(),
                         std::vector<composition::ParameterDoc> extra = {}) {
  return composition::SchemaRegistry::global().add(
      std::move(type),
      [table, extra] {
        composition::ParameterSchema schema = composition::schema_of(table());
        schema.rows.insert(schema.rows.end(), extra.begin(), extra.end());
        return schema;
      },
      [table](const composition::Parameters& block) {
        return composition::effective_of(table(), block);
      });
}

}  // namespace engrais::components

// ENGRAIS_REGISTER_PARAMETER_TABLE(TypeName, TableFunction[, extra rows]): TableFunction returns
// a const reference to the component's table.
#define ENGRAIS_REGISTER_PARAMETER_TABLE(TypeName, ...)                                       \
  namespace {                                                                                 \
  [[maybe_unused]] const bool ENGRAIS_PARAMETERS_CONCAT(engrais_parameter_table_, __LINE__) = \
      ::engrais::components::register_parameters(TypeName, __VA_ARGS__);                      \
  }
