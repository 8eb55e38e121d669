#include "engrais/composition/dds_bridge.hpp"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <vector>

#include "engrais/composition/clock_offset.hpp"
#include "engrais/composition/dds_loopback.hpp"
#include "engrais/composition/error.hpp"
#include "engrais/statistics/percentile.hpp"

namespace engrais::composition {

namespace dds = eprosima::fastdds::dds;

SecurityFiles security_files(const std::string& dir, const std::string& identity) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path base = fs::absolute(dir, ec);
  const auto need = [&](const std::string& name) {
    const fs::path p = base / name;
    if (!fs::is_regular_file(p, ec))
      throw GraphError("DDS-Security: " + p.string() + " does not exist (make it with " +
                       "scripts/make-security.sh GRAPH " + dir + ")");
    return p.string();
  };
  return {need("ca.cert.pem"), need("governance.p7s"), need(identity + ".cert.pem"),
          need(identity + ".key.pem"), need(identity + ".permissions.p7s")};
}
namespace rtps = eprosima::fastrtps::rtps;

namespace {

template <class Qos>
void apply_qos(Qos& q, const TopicQos& qos) {
  q.reliability().kind =
      qos.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind =
      qos.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = qos.depth;
}

class WriterListener final : public dds::DataWriterListener {
 public:
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
    matched.store(static_cast<std::size_t>(s.current_count));
  }
  std::atomic<std::size_t> matched{0};
};

std::string describe(const rtps::RemoteLocatorList& locators) {
  std::string out;
  auto add = [&out](const rtps::Locator_t& l) {
    out += (out.empty() ? "" : " ") + rtps::IPLocator::to_string(l);
  };
  for (const auto& l : locators.unicast) add(l);
  for (const auto& l : locators.multicast) add(l);
  return out;
}

// Logs every remote participant with the locators it announces, so that a run's log shows where
// its DDS traffic goes. Called on a Fast DDS thread: its logger reads no graph clock.
class DiscoveryLogger final : public dds::DomainParticipantListener {
 public:
  explicit DiscoveryLogger(std::shared_ptr<LogSink> sink)
      : logger_("dds", nullptr, std::move(sink)) {}

  void on_participant_discovery(dds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
    {
      std::lock_guard lock(mutex_);
      names_[info.info.m_guid.guidPrefix] = info.info.m_participantName.c_str();
    }
    logger_.info("discovered participant '" + std::string(info.info.m_participantName.c_str()) +
                 "'; metatraffic locators: " + describe(info.info.metatraffic_locators) +
                 "; data locators: " + describe(info.info.default_locators));
  }

  std::string name_of(const rtps::GuidPrefix_t& prefix) const {
    std::lock_guard lock(mutex_);
    const auto it = names_.find(prefix);
    return it == names_.end() ? std::string("an undiscovered participant") : "'" + it->second + "'";
  }

 private:
  Logger logger_;
  mutable std::mutex mutex_;
  std::map<rtps::GuidPrefix_t, std::string> names_;
};

Time to_time(const rtps::Time_t& t) {
  return Time(t.to_ns());
}

// The clock of each remote participant against this host's, from its samples' source stamps
// (clock_offset.hpp). Beyond the budget it is logged as a warning with the offset measured, and
// the stamps of its messages are moved into this host's clock, so that staleness checks (the
// selector's max_message_age) judge the data's age rather than the boards' disagreement. Called
// on Fast DDS threads: its logger reads no graph clock.
class ClockWatch {
 public:
  ClockWatch(std::shared_ptr<LogSink> sink, const DiscoveryLogger& names)
      : logger_("dds", nullptr, std::move(sink)), names_(names) {}

  // The shift that carries the stamps of this sample into this host's clock: zero within the
  // budget.
  Duration observe(const rtps::GuidPrefix_t& writer, Time source, Time reception,
                   const std::string& topic) {
    std::lock_guard lock(mutex_);
    Entry& e = entries_[writer];
    e.estimator.add(source, reception);
    // Until it has an estimate (at start, after a gap) the last correction stands.
    const std::optional<Duration> estimate = e.estimator.min_delay();
    if (!estimate) return e.correction;
    const Duration min_delay = *estimate;
    const bool over = min_delay > kClockOffsetBudget || min_delay < -kClockOffsetBudget;
    const auto seconds = [](Duration d) {
      char text[32];
      std::snprintf(text, sizeof text, "%.3f", std::abs(to_seconds(d)));
      return std::string(text);
    };
    if (over && (!e.warned || min_delay - e.reported > kClockOffsetBudget ||
                 e.reported - min_delay > kClockOffsetBudget)) {
      logger_.warn("the clock of " + names_.name_of(writer) + " is " + seconds(min_delay) + " s " +
                   (min_delay > Duration{0} ? "behind" : "ahead of") +
                   " this host's (smallest delay of its samples on " + topic + ", budget " +
                   seconds(kClockOffsetBudget) +
                   " s); its stamps are moved into this host's clock. Keep the boards' clocks "
                   "together (chrony or NTP)");
      e.warned = true;
      e.reported = min_delay;
    } else if (!over && e.warned) {
      logger_.info("the clock of " + names_.name_of(writer) + " is back within " +
                   seconds(kClockOffsetBudget) + " s of this host's (" + seconds(min_delay) +
                   " s)");
      e.warned = false;
    }
    e.correction = over ? min_delay : Duration{0};
    return e.correction;
  }

 private:
  struct Entry {
    ClockOffsetEstimator estimator;
    bool warned = false;
    Duration reported{0};
    Duration correction{0};
  };
  Logger logger_;
  const DiscoveryLogger& names_;
  std::mutex mutex_;
  std::map<rtps::GuidPrefix_t, Entry> entries_;
};

class ReaderListener final : public dds::DataReaderListener {
 public:
  ReaderListener(Topic& topic, dds::TypeSupport type, rtps::GuidPrefix_t own_prefix,
                 ClockWatch& clocks)
      : topic_(&topic),
        type_(std::move(type)),
        own_prefix_(own_prefix),
        clocks_(&clocks),
        shift_(topic.type()->shift_stamp) {}

  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    void* data = type_->createData();
    while (reader->take_next_sample(data, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || info.sample_identity.writer_guid().guidPrefix == own_prefix_)
        continue;
      record_delay(info.reception_timestamp.to_ns() - info.source_timestamp.to_ns());
      const Duration shift = clocks_->observe(info.sample_identity.writer_guid().guidPrefix,
                                              to_time(info.source_timestamp),
                                              to_time(info.reception_timestamp), topic_->name());
      if (shift != Duration{0} && shift_) shift_(data, shift);
      auto type = type_;
      std::shared_ptr<const void> message(
          data, [type](const void* p) { type->deleteData(const_cast<void*>(p)); });
      topic_->deliver_local(message);
      data = type_->createData();
    }
    type_->deleteData(data);
  }

  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
    matched.store(static_cast<std::size_t>(s.current_count));
  }

  std::atomic<std::size_t> matched{0};

  const std::string& topic_name() const { return topic_->name(); }

  // "N samples, p50 ..., p99 ..., max ..." of the delays recorded so far (the project's one
  // percentile, statistics/percentile.hpp), or "" when none.
  std::string delay_summary() const {
    std::vector<double> ms;
    {
      std::lock_guard lock(mutex_);
      ms.reserve(delays_ns_.size());
      for (const std::int64_t ns : delays_ns_) ms.push_back(static_cast<double>(ns) * 1e-6);
    }
    if (ms.empty()) return {};
    const auto at = [&](double q) { return statistics::percentile(ms, q); };
    char text[160];
    std::snprintf(text, sizeof text,
                  "%zu samples, p50 %.3f ms, p99 %.3f ms, min %.3f ms, max %.3f ms", ms.size(),
                  at(0.5), at(0.99), at(0.0), at(1.0));
    return text;
  }

 private:
  // Writer's source stamp to this reader's reception stamp: both are the hosts' real-time clocks,
  // so this is the hop's latency when the clocks agree (always within one machine).
  void record_delay(std::int64_t ns) {
    constexpr std::size_t kMaxKept = 1u << 18;  // a bound on memory for a long run
    std::lock_guard lock(mutex_);
    if (delays_ns_.size() < kMaxKept) delays_ns_.push_back(ns);
  }

  mutable std::mutex mutex_;
  std::vector<std::int64_t> delays_ns_;
  Topic* topic_;
  dds::TypeSupport type_;
  rtps::GuidPrefix_t own_prefix_;
  ClockWatch* clocks_;
  TypeSupport::StampShift shift_;
};

rtps::Locator_t parse_server(const std::string& text) {
  const auto colon = text.rfind(':');
  const std::string ip = colon == std::string::npos ? text : text.substr(0, colon);
  int port = 11811;
  if (colon != std::string::npos) {
    try {
      port = std::stoi(text.substr(colon + 1));
    } catch (const std::exception&) {
      throw GraphError("discovery server '" + text + "': port is not a number");
    }
  }
  rtps::Locator_t locator;
  if (!rtps::IPLocator::setIPv4(locator, ip)) {
    throw GraphError("discovery server '" + text + "': '" + ip + "' is not an IPv4 address");
  }
  locator.port = static_cast<std::uint32_t>(port);
  return locator;
}

}  // namespace

struct DdsBridge::Impl {
  Logger logger;
  DiscoveryLogger discovery_logger;
  ClockWatch clocks;
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  std::map<std::string, dds::TypeSupport> types;
  std::map<std::string, dds::Topic*> topics;
  std::vector<dds::DataWriter*> writers;
  std::vector<std::unique_ptr<WriterListener>> writer_listeners;
  std::vector<std::unique_ptr<ReaderListener>> reader_listeners;
  std::vector<dds::DataReader*> readers;

  Impl(const DdsSettings& s, std::shared_ptr<LogSink> sink, const Clock& clock)
      : logger("dds", &clock, sink), discovery_logger(sink), clocks(sink, discovery_logger) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    // The default QoS honours FASTRTPS_DEFAULT_PROFILES_FILE and ROS_DISCOVERY_SERVER.
    factory->load_profiles();
    dds::DomainParticipantQos pqos;
    factory->get_default_participant_qos(pqos);
    pqos.name(s.participant_name);
    if (!s.discovery_server.empty()) {
      auto& discovery = pqos.wire_protocol().builtin.discovery_config;
      discovery.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
      eprosima::fastdds::rtps::RemoteServerAttributes server;
      server.ReadguidPrefix(eprosima::fastdds::rtps::DEFAULT_ROS2_SERVER_GUIDPREFIX);
      server.metatrafficUnicastLocatorList.push_back(parse_server(s.discovery_server));
      discovery.m_DiscoveryServers.push_back(server);
      discovery.discoveryServer_client_syncperiod = eprosima::fastrtps::Duration_t(0, 250000000);
      logger.info("discovery through server " + s.discovery_server);
    }
    if (s.loopback_only || env_flag(kLoopbackEnv)) {
      restrict_to_loopback(pqos);
      logger.info("loopback only: UDPv4 on 127.0.0.1, unicast discovery");
    } else if (const char* address = std::getenv(kInterfaceEnv); address && *address) {
      restrict_to_address(pqos, address);
      logger.info(std::string("interface only: UDPv4 on ") + address + ", no multicast" +
                  (s.discovery_server.empty() && s.discovery_peers.empty() &&
                           !std::getenv("ROS_DISCOVERY_SERVER")
                       ? "; without a discovery server no peer is found"
                       : ""));
    }
    if (!s.discovery_peers.empty()) {
      // Port 0: Fast DDS sends to the domain's well-known ports of the first participants of
      // each peer (maxInitialPeersRange).
      auto& peers = pqos.wire_protocol().builtin.initialPeersList;
      std::string list;
      for (const auto& ip : s.discovery_peers) {
        rtps::Locator_t locator;
        if (!rtps::IPLocator::setIPv4(locator, ip))
          throw GraphError("discovery peer '" + ip + "' is not an IPv4 address");
        peers.push_back(locator);
        list += (list.empty() ? "" : " ") + ip;
      }
      logger.info("simple discovery also by unicast to " + list);
    }
    if (!s.security_dir.empty()) {
      // Authentication (PKI-DH against the CA), access control (the signed governance and
      // this host's signed permissions) and AES-GCM-GMAC encryption: a participant without a
      // certificate from the CA is not matched, and this one may only publish and subscribe
      // what its permissions grant.
      const SecurityFiles f = security_files(s.security_dir, s.security_identity);
      auto& props = pqos.properties().properties();
      const auto set = [&](const std::string& name, const std::string& value) {
        props.emplace_back(name, value);
      };
      set("dds.sec.auth.plugin", "builtin.PKI-DH");
      set("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + f.ca);
      set("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + f.certificate);
      set("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + f.key);
      set("dds.sec.access.plugin", "builtin.Access-Permissions");
      set("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + f.ca);
      set("dds.sec.access.builtin.Access-Permissions.governance", "file://" + f.governance);
      set("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + f.permissions);
      set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
      logger.info("DDS-Security on: identity '" + s.security_identity + "' from " + s.security_dir);
    }
    check_loopback_requirement(pqos, s.participant_name);
    // Participant discovery is reported whatever the mask; the mask keeps the endpoints' own
    // statuses with their listeners.
    participant =
        factory->create_participant(s.domain_id, pqos, &discovery_logger, dds::StatusMask::none());
    if (!participant)
      throw std::runtime_error("Fast DDS: cannot create a participant on domain " +
                               std::to_string(s.domain_id));
    publisher = participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber = participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  }

  ~Impl() {
    if (!participant) return;
    for (const auto& l : reader_listeners) {
      const std::string summary = l->delay_summary();
      if (!summary.empty())
        logger.info("hop delay of " + l->topic_name() +
                    " (writer's source stamp to reception): " + summary);
    }
    participant->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }

  std::pair<dds::Topic*, dds::TypeSupport> topic_for(const Topic& topic) {
    if (!topic.type()) throw GraphError("topic '" + topic.name() + "' has no type");
    const std::string graph_type(topic.type()->name);
    auto type_it = types.find(graph_type);
    if (type_it == types.end()) {
      dds::TypeSupport ts(topic.type()->make_dds_type());
      ts.register_type(participant);
      type_it = types.emplace(graph_type, ts).first;
    }
    auto topic_it = topics.find(topic.name());
    if (topic_it == topics.end()) {
      // ROS 2 convention: topic "/a/b" is "rt/a/b" on the wire.
      dds::Topic* t = participant->create_topic(
          "rt" + topic.name(), type_it->second.get_type_name(), dds::TOPIC_QOS_DEFAULT);
      if (!t) throw std::runtime_error("Fast DDS: cannot create topic rt" + topic.name());
      topic_it = topics.emplace(topic.name(), t).first;
    }
    return {topic_it->second, type_it->second};
  }
};

DdsBridge::DdsBridge(DdsSettings settings, std::shared_ptr<LogSink> log_sink, const Clock& clock)
    : impl_(std::make_unique<Impl>(settings, std::move(log_sink), clock)) {}

DdsBridge::~DdsBridge() = default;

void DdsBridge::export_topic(Topic& topic, const TopicQos& qos) {
  auto [dds_topic, type] = impl_->topic_for(topic);
  dds::DataWriterQos wq = dds::DATAWRITER_QOS_DEFAULT;
  apply_qos(wq, qos);
  auto listener = std::make_unique<WriterListener>();
  dds::DataWriter* writer = impl_->publisher->create_datawriter(dds_topic, wq, listener.get());
  if (!writer) throw std::runtime_error("Fast DDS: cannot create a writer for " + topic.name());
  impl_->writers.push_back(writer);
  impl_->writer_listeners.push_back(std::move(listener));
  topic.add_remote_sink([writer](const std::shared_ptr<const void>& message) {
    // DataWriter::write serialises synchronously; it only reads the sample.
    writer->write(const_cast<void*>(message.get()));
  });
  impl_->logger.info("exporting " + topic.name() + " (" + topic.type_name() + ")");
}

void DdsBridge::import_topic(Topic& topic, const TopicQos& qos) {
  auto [dds_topic, type] = impl_->topic_for(topic);
  dds::DataReaderQos rq = dds::DATAREADER_QOS_DEFAULT;
  apply_qos(rq, qos);
  auto listener = std::make_unique<ReaderListener>(
      topic, type, impl_->participant->guid().guidPrefix, impl_->clocks);
  dds::DataReader* reader = impl_->subscriber->create_datareader(dds_topic, rq, listener.get());
  if (!reader) throw std::runtime_error("Fast DDS: cannot create a reader for " + topic.name());
  impl_->readers.push_back(reader);
  impl_->reader_listeners.push_back(std::move(listener));
  impl_->logger.info("importing " + topic.name() + " (" + topic.type_name() + ")");
}

std::size_t DdsBridge::writer_count() const {
  return impl_->writers.size();
}
std::size_t DdsBridge::reader_count() const {
  return impl_->readers.size();
}

std::size_t DdsBridge::matched_count() const {
  std::size_t n = 0;
  for (const auto& l : impl_->writer_listeners) n += l->matched.load();
  for (const auto& l : impl_->reader_listeners) n += l->matched.load();
  return n;
}

}  // namespace engrais::composition
