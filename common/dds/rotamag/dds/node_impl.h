#pragma once
// Template implementations of node.h (included at its end; do not include directly).
#include <stdexcept>
#include <thread>

#include <fastdds/dds/core/status/DeadlineMissedStatus.hpp>
#include <fastdds/dds/core/status/IncompatibleQosStatus.hpp>
#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <spdlog/spdlog.h>

namespace rotamag::dds {

// ---------------------------------------------------------------- Writer

template <class T>
Writer<T>::Writer(Node& node, eprosima::fastdds::dds::DataWriter* w)
    : node_(&node), writer_(w), link_(node.attach(w)), count_(node.makeCount(w->get_topic()->get_name(), true)) {}

template <class T>
Writer<T>::~Writer() {
  std::lock_guard<std::mutex> lock(link_->mutex);
  if (link_->node != nullptr) link_->node->release(*link_);
}

template <class T>
bool Writer<T>::write(T& sample) {
  if (sample.header().stamp_ns() == 0) sample.header().stamp_ns(nowNs());
  sample.header().seq(seq_.fetch_add(1) + 1);
  // The link lock keeps the Node from deleting the DataWriter while this write is in flight.
  std::lock_guard<std::mutex> lock(link_->mutex);
  if (link_->node == nullptr) return false;  // the Node is gone: nothing can be sent
  const auto rc = writer_->write(&sample, eprosima::fastdds::dds::HANDLE_NIL);
  if (rc != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    node_->count("write_failures");
    if (!warned_.exchange(true)) {
      spdlog::warn("[{}] write on '{}' refused (return code {}); further failures only counted",
                   node_->serviceName(), writer_->get_topic()->get_name(), rc());
    }
    return false;
  }
  written_.fetch_add(1);
  count_->n.fetch_add(1);
  node_->last_write_steady_ns_.store(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count(),
      std::memory_order_relaxed);
  return true;
}

template <class T>
bool Writer<T>::setOwnershipStrength(uint32_t strength) {
  std::lock_guard<std::mutex> lock(link_->mutex);
  return link_->node != nullptr && detail::setOwnershipStrength(writer_, strength);
}

template <class T>
int Writer<T>::matched() const {
  std::lock_guard<std::mutex> lock(link_->mutex);
  if (link_->node == nullptr) return 0;
  eprosima::fastdds::dds::PublicationMatchedStatus status;
  writer_->get_publication_matched_status(status);
  return status.current_count;
}

template <class T>
bool Writer<T>::waitForMatch(std::chrono::milliseconds timeout, int count) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (matched() < count) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

template <class T>
bool Writer<T>::waitForAcknowledgments(std::chrono::milliseconds timeout) const {
  std::lock_guard<std::mutex> lock(link_->mutex);
  if (link_->node == nullptr) return false;
  const auto ms = timeout.count();
  const eprosima::fastrtps::Duration_t d(static_cast<int32_t>(ms / 1000), static_cast<uint32_t>((ms % 1000) * 1000000));
  return writer_->wait_for_acknowledgments(d) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
}

// ---------------------------------------------------------------- Reader

// Takes every sample on the DDS thread: latest copy, counters, callback. Allocation-free after the first sample
// of a size (the scratch sample and latest_ keep their buffers).
template <class T>
class Reader<T>::Listener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  Listener(Reader<T>* owner, Node* node) : owner_(owner), node_(node) {}

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;  // dispose / unregister notifications carry no data
      if (owner_->count_->counted && node_->deferringDelivery()) {
        // Lock-step: delivered when the next tick is handled (Node::runDeferred); counted now, so the tick's
        // gate knows it is here.
        Reader<T>* owner = owner_;
        node_->defer(owner_->count_, [owner, s = sample_, info] { owner->deliver(s, info); });
        continue;
      }
      owner_->deliver(sample_, info);
      owner_->count_->n.fetch_add(1);  // processed: what the lock-step waits for
      if (owner_->count_->counted) node_->notifyProcessed();
      flowing_.store(true);
    }
  }

  // The stream fell silent for a deadline (rotamag/dds/topic_timing.h): counted once per silence, so an idle
  // planner is one count, not one per period.
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader* reader,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&) override {
    if (!flowing_.exchange(false)) return;
    const std::string topic = reader->get_topicdescription()->get_name();
    node_->count("deadline_missed:" + topic);
    spdlog::warn("[{}] '{}' silent for longer than its deadline", node_->serviceName(), topic);
  }

  // A peer's QoS cannot match this reader's (e.g. an outside writer without the topic's deadline): say so, it is
  // otherwise silent.
  void on_requested_incompatible_qos(eprosima::fastdds::dds::DataReader* reader,
                                     const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& status) override {
    const std::string topic = reader->get_topicdescription()->get_name();
    node_->count("incompatible_qos:" + topic);
    spdlog::warn("[{}] a writer of '{}' does not match: incompatible QoS (policy id {})", node_->serviceName(), topic,
                 status.last_policy_id);
  }

  void on_liveliness_changed(eprosima::fastdds::dds::DataReader* reader,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& status) override {
    const std::string topic = reader->get_topicdescription()->get_name();
    if (status.not_alive_count_change > 0) {
      node_->count("liveliness_lost:" + topic);
      spdlog::warn("[{}] a writer of '{}' lost its liveliness ({} alive, {} not alive)", node_->serviceName(), topic,
                   status.alive_count, status.not_alive_count);
    } else if (status.alive_count_change > 0 && status.not_alive_count_change < 0) {
      spdlog::info("[{}] a writer of '{}' is alive again", node_->serviceName(), topic);
    }
  }

 private:
  Reader<T>* owner_;
  Node* node_;  // valid while the DataReader exists: the Node deletes its readers before it dies
  T sample_;
  std::atomic<bool> flowing_{false};
};

template <class T>
void Reader<T>::deliver(const T& sample, const eprosima::fastdds::dds::SampleInfo& info) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = sample;
    received_.fetch_add(1);
  }
  cv_.notify_all();
  node_->count("received");
  if (callback_) callback_(sample, info);
}

template <class T>
Reader<T>::~Reader() {
  if (count_ && link_) {
    std::lock_guard<std::mutex> lock(link_->mutex);
    if (link_->node != nullptr) {
      std::lock_guard<std::mutex> delivery(link_->node->deliveryMutex());  // no deferred delivery after this
      count_->alive.store(false);
    } else {
      count_->alive.store(false);
    }
  }
  if (!link_) return;
  // Deleting the DataReader first waits for a callback in flight; only then may the listener go.
  std::lock_guard<std::mutex> lock(link_->mutex);
  if (link_->node != nullptr) link_->node->release(*link_);
}

template <class T>
std::optional<T> Reader<T>::latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

template <class T>
int Reader<T>::matched() const {
  std::lock_guard<std::mutex> lock(link_->mutex);
  if (link_->node == nullptr) return 0;
  eprosima::fastdds::dds::SubscriptionMatchedStatus status;
  reader_->get_subscription_matched_status(status);
  return status.current_count;
}

template <class T>
bool Reader<T>::waitForMatch(std::chrono::milliseconds timeout, int count) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (matched() < count) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

template <class T>
std::optional<T> Reader<T>::waitForSample(std::chrono::milliseconds timeout, uint64_t after_count) const {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!cv_.wait_for(lock, timeout, [&] { return received_.load() > after_count; })) return std::nullopt;
  return latest_;
}

// ---------------------------------------------------------------- Node factories

template <class PubSubT>
std::unique_ptr<Writer<typename PubSubT::type>> Node::makeWriter(const std::string& topic_name,
                                                                 const std::string& role) {
  using T = typename PubSubT::type;
  eprosima::fastdds::dds::Topic* t = topicFor(topic_name, eprosima::fastdds::dds::TypeSupport(new PubSubT()));
  eprosima::fastdds::dds::DataWriter* w = createWriter(t, role);
  return std::make_unique<Writer<T>>(*this, w);
}

template <class PubSubT>
std::unique_ptr<Reader<typename PubSubT::type>> Node::makeReader(const std::string& topic_name,
                                                                 const std::string& role,
                                                                 typename Reader<typename PubSubT::type>::Callback cb) {
  using T = typename PubSubT::type;
  eprosima::fastdds::dds::Topic* t = topicFor(topic_name, eprosima::fastdds::dds::TypeSupport(new PubSubT()));
  auto reader = std::make_unique<Reader<T>>();
  reader->callback_ = std::move(cb);
  reader->node_ = this;
  reader->listener_ = std::make_unique<typename Reader<T>::Listener>(reader.get(), this);
  reader->count_ = makeCount(topic_name, false);
  // Samples may arrive as soon as the DataReader exists; the listener needs only what is set above.
  reader->reader_ = createReader(t, role, reader->listener_.get());
  reader->link_ = attach(reader->reader_);
  return reader;
}

}  // namespace rotamag::dds
