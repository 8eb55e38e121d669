#include "engrais/composition/bus.hpp"

#include "engrais/composition/error.hpp"

namespace engrais::composition {

void Topic::publish(const std::shared_ptr<const void>& message) const {
  for (const auto& sink : remote_sinks_) sink(message);
  deliver_local(message);
}

void Topic::deliver_local(const std::shared_ptr<const void>& message) const {
  for (const auto& callback : subscribers_) executor_->post(Delivery{callback.get(), message});
}

void Topic::add_subscriber(MessageCallback callback) {
  subscribers_.push_back(std::make_unique<MessageCallback>(std::move(callback)));
}

Topic& Bus::get_or_create(std::string_view name) {
  auto it = topics_.find(name);
  if (it == topics_.end()) {
    it = topics_.emplace(std::string(name), std::make_unique<Topic>(std::string(name), *executor_))
             .first;
  }
  return *it->second;
}

void Bus::expect_type(std::string_view topic, std::string_view type_name, std::string_view origin) {
  Topic& t = get_or_create(topic);
  t.type_name_ = std::string(type_name);
  t.type_origin_ = std::string(origin);
}

Topic& Bus::declare(std::string_view topic, const TypeSupport& type, std::string_view component,
                    Endpoint role, std::string_view origin) {
  if (topic.empty() || topic.front() != '/') {
    throw GraphError(std::string(origin) + ": topic '" + std::string(topic) +
                     "' must be absolute (start with '/')");
  }
  Topic& t = get_or_create(topic);
  const std::string verb = role == Endpoint::kPublisher ? "publishes" : "subscribes to";
  if (!t.type_name_.empty() && t.type_name_ != type.name) {
    throw GraphError(std::string(origin) + ": component '" + std::string(component) + "' " + verb +
                     " '" + std::string(topic) + "' as " + std::string(type.name) + ", but " +
                     t.type_origin_ + " declared it as " + t.type_name_);
  }
  if (t.type_name_.empty()) {
    t.type_name_ = std::string(type.name);
    t.type_origin_ = std::string(origin) + " (component '" + std::string(component) + "')";
  }
  t.type_ = &type;
  t.uses_.push_back({std::string(component), role});
  return t;
}

Topic* Bus::find(std::string_view topic) {
  auto it = topics_.find(topic);
  return it == topics_.end() ? nullptr : it->second.get();
}

std::vector<Topic*> Bus::topics() {
  std::vector<Topic*> out;
  for (auto& [name, t] : topics_) out.push_back(t.get());
  return out;
}

}  // namespace engrais::composition
