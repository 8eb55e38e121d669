// The graph loader on arbitrary text. A mistake must be a GraphError, nothing else; and a graph
// that loads, written back as a graph file, must load again to the same graph.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engrais/composition/error.hpp"
#include "engrais/composition/graph.hpp"

using namespace engrais::composition;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  GraphSpec first;
  try {
    first = parse_graph(text, "fuzz.yaml");
  } catch (const GraphError&) {
    return 0;
  }
  const std::string written = write_graph(first);
  GraphSpec second;
  try {
    second = parse_graph(written, "written.yaml");
  } catch (const GraphError& e) {
    std::fprintf(stderr, "the written graph does not load: %s\n%s\n", e.what(), written.c_str());
    std::abort();
  }
  std::string why;
  if (!same_graph(first, second, &why)) {
    std::fprintf(stderr, "the written graph differs in %s:\n%s\n", why.c_str(), written.c_str());
    std::abort();
  }
  return 0;
}
