#include "transport/reader.h"

#include <google/protobuf/message_lite.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

#include "envelope.h"
#include "transport/dds_error.h"
#include "transport/envelope_decoder.h"

namespace gp::transport {
namespace {

using Clock = std::chrono::steady_clock;

// Returns a reader loan however the sample is handled.
class Loan {
 public:
  explicit Loan(dds_entity_t reader) : reader_(reader) {}
  ~Loan() {
    if (count_ <= 0) return;
    const dds_return_t ret = dds_return_loan(reader_, samples_, count_);
    if (ret < 0) spdlog::debug("{}", dds_error_text("dds_return_loan", ret));
  }
  Loan(const Loan&) = delete;
  Loan& operator=(const Loan&) = delete;

  // dds_take of at most one sample into a loan; the count taken (0 or 1).
  int32_t take_one(dds_sample_info_t& info) {
    samples_[0] = nullptr;
    count_ = check_dds(dds_take(reader_, samples_, &info, 1, 1), "dds_take");
    return count_;
  }
  const graphprox_wire_Envelope& sample() const {
    return *static_cast<const graphprox_wire_Envelope*>(samples_[0]);
  }

 private:
  dds_entity_t reader_;
  void* samples_[1] = {nullptr};
  int32_t count_ = 0;
};

}  // namespace

EnvelopeReader::EnvelopeReader(std::shared_ptr<NodeCore> core, Topic topic)
    : topic_(topic), counters_(std::make_shared<ReceiveCounters>()) {
  if (core->closed()) {
    throw TransportError("create reader: node shut down", DDS_RETCODE_ALREADY_DELETED);
  }
  const TopicSpec& spec = topic_spec(topic);
  validator_ = std::make_unique<EnvelopeValidator>(
      core->run_id, spec.kind, core->settings.max_payload_bytes(spec.kind), *counters_);
  const QosPtr qos = reader_qos(topic, core->settings);
  reader_ = OwnedEntity(
      core, check_dds(dds_create_reader(core->subscriber, core->topic(topic), qos.get(), nullptr),
                      "dds_create_reader"));
  condition_ = OwnedEntity(core, check_dds(dds_create_readcondition(reader_.get(), DDS_ANY_STATE),
                                           "dds_create_readcondition"));
  waitset_ =
      OwnedEntity(core, check_dds(dds_create_waitset(core->participant), "dds_create_waitset"));
  check_dds(dds_waitset_attach(waitset_.get(), condition_.get(), 0), "dds_waitset_attach");
  std::lock_guard<std::mutex> lock(core->counters_mutex);
  core->counters.push_back(counters_);
}

EnvelopeReader::Outcome EnvelopeReader::take_one(google::protobuf::MessageLite& out,
                                                 SampleInfo& info) {
  Loan loan(reader_.get());
  dds_sample_info_t si;
  if (loan.take_one(si) == 0) return Outcome::kNone;
  // Samples without data announce a writer leaving (keyless topics).
  if (!si.valid_data) return Outcome::kRejected;
  const graphprox_wire_Envelope& e = loan.sample();
  EnvelopeView view;
  view.run_id = e.run_id ? e.run_id : "";
  view.sender_id = e.sender_id ? e.sender_id : "";
  view.sequence = e.sequence_number;
  view.kind = e.kind;
  view.payload_size = e.payload._length;
  view.writer = si.publication_handle;
  if (!decode_envelope(*validator_, *counters_, view, e.payload._buffer, out)) {
    return Outcome::kRejected;
  }
  info.sender_id.assign(view.sender_id);
  info.sequence = view.sequence;
  return Outcome::kAccepted;
}

bool EnvelopeReader::take_into(google::protobuf::MessageLite& out, SampleInfo& info,
                               double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(std::max(0.0, timeout_s));
  for (;;) {
    if (core().closed()) return false;
    Outcome outcome;
    try {
      outcome = take_one(out, info);
    } catch (const TransportError&) {
      if (core().closed()) return false;  // shut down from another thread meanwhile
      throw;
    }
    if (outcome == Outcome::kAccepted) return true;
    if (outcome == Outcome::kRejected) continue;
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now());
    if (left.count() <= 0) return false;
    const dds_return_t ret = dds_waitset_wait(waitset_.get(), nullptr, 0, left.count());
    if (ret < 0) {
      if (core().closed()) return false;
      throw TransportError("dds_waitset_wait", ret);
    }
  }
}

bool EnvelopeReader::wait_for_writers(uint32_t writers, double timeout_s) const {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    if (core().closed()) return false;
    dds_subscription_matched_status_t status;
    check_dds(dds_get_subscription_matched_status(reader_.get(), &status),
              "dds_get_subscription_matched_status");
    if (status.current_count >= writers) return true;
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace gp::transport
