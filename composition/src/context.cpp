#include "engrais/composition/context.hpp"

#include "engrais/composition/error.hpp"
#include "engrais/composition/port_topic.hpp"

namespace engrais::composition {

std::uint64_t mix_seed(std::uint64_t seed, std::string_view label) {
  // FNV-1a over the label, then splitmix64 finalisation: cheap and well spread.
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : label) h = (h ^ c) * 1099511628211ULL;
  std::uint64_t z = seed ^ h;
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

Context::Context(Config config, Bus& bus)
    : config_(std::move(config)),
      bus_(&bus),
      logger_(config_.name, &bus.executor().clock(), config_.log_sink),
      seed_(mix_seed(config_.graph_seed, config_.name)) {}

std::string Context::resolve(std::string_view port) const {
  used_ports_.insert(std::string(port));
  return topic_of(port);
}

std::string Context::topic_of(std::string_view port) const {
  return port_topic(config_.remaps, config_.topic_namespace, std::string(port));
}

void Context::check_all_remaps_used() const {
  for (const auto& [port, topic] : config_.remaps) {
    if (used_ports_.count(port)) continue;
    std::string ports;
    for (const auto& p : used_ports_) ports += (ports.empty() ? "" : ", ") + p;
    const auto at = config_.remap_origins.find(port);
    throw GraphError((at == config_.remap_origins.end() ? config_.origin : at->second) +
                     ": component '" + config_.name + "': remap of unknown port '" + port +
                     "' (ports: " + (ports.empty() ? std::string("none") : ports) + ")");
  }
}

std::map<std::string, std::string> Context::port_topics() const {
  std::map<std::string, std::string> out;
  for (const auto& port : used_ports_) out[port] = topic_of(port);
  return out;
}

TimerQueue::Id Context::timer(Duration period, std::function<void()> callback) {
  if (period <= Duration{0}) {
    throw std::invalid_argument(config_.origin + ": component '" + config_.name +
                                "': timer period must be positive");
  }
  return bus_->executor().add_timer(period, std::move(callback));
}

std::mt19937_64 Context::make_rng(std::string_view stream) const {
  return std::mt19937_64(mix_seed(seed_, stream));
}

}  // namespace engrais::composition
