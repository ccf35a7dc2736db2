// A damaged policy file never crashes `graphprox eval` or `plan`: a real
// exported policy (a committed one) with a record of its zip archive cut
// short, its weights altered (still finite) or its probe altered makes both
// exit 2 naming the file and the problem.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "run_command.h"
#include "test_support.h"
#include "wire.pb.h"

namespace gp {
namespace {

using gp::test::contains;
using gp::test::slurp;

const std::string kBinary = std::string(GRAPHPROX_BIN_DIR) + "/graphprox";
const std::string kPolicyDir =
    std::string(GRAPHPROX_SOURCE_DIR) + "/policies/warehouse40-30-graphprox";
const std::string kPolicy = kPolicyDir + "/policy.pt";
const std::string kConfig = kPolicyDir + "/config.textproto";

uint32_t u32(const std::string& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}
uint16_t u16(const std::string& b, size_t at) {
  uint16_t v;
  std::memcpy(&v, b.data() + at, 2);
  return v;
}
uint64_t u64(const std::string& b, size_t at) {
  uint64_t v;
  std::memcpy(&v, b.data() + at, 8);
  return v;
}
void put32(std::string& b, size_t at, uint32_t v) { std::memcpy(&b[at], &v, 4); }
void put64(std::string& b, size_t at, uint64_t v) { std::memcpy(&b[at], &v, 8); }

// The records of a stored (uncompressed) zip archive, as torch writes them.
struct ZipRecord {
  std::string name;
  size_t central;  // offset of its central directory entry
  size_t local;    // offset of its local header
  size_t data;     // offset of its data
  uint32_t size;
};

std::vector<ZipRecord> zip_records(const std::string& zip) {
  size_t eocd = zip.rfind(std::string("PK\x05\x06", 4));
  EXPECT_NE(eocd, std::string::npos);
  const uint16_t count = u16(zip, eocd + 10);
  size_t at = u32(zip, eocd + 16);
  std::vector<ZipRecord> out;
  for (int i = 0; i < count; ++i) {
    ZipRecord r;
    r.central = at;
    r.size = u32(zip, at + 20);
    const uint16_t name_len = u16(zip, at + 28), extra = u16(zip, at + 30),
                   comment = u16(zip, at + 32);
    r.local = u32(zip, at + 42);
    r.name = zip.substr(at + 46, name_len);
    r.data = r.local + 30 + u16(zip, r.local + 26) + u16(zip, r.local + 28);
    out.push_back(r);
    at += 46 + name_len + extra + comment;
  }
  return out;
}

// `zip` with record `r` cut to `keep` bytes: the declared sizes say so, and
// every later offset moves up (a consistent archive with a short record).
std::string truncate_record(std::string zip, const ZipRecord& r, uint32_t keep) {
  const uint32_t cut = r.size - keep;
  for (const ZipRecord& other : zip_records(zip)) {
    if (other.name == r.name) {
      put32(zip, other.central + 20, keep);
      put32(zip, other.central + 24, keep);
    }
    if (other.local > r.data)
      put32(zip, other.central + 42, static_cast<uint32_t>(other.local - cut));
  }
  const size_t eocd = zip.rfind(std::string("PK\x05\x06", 4));
  put32(zip, eocd + 16, u32(zip, eocd + 16) - cut);
  // torch writes the ZIP64 end records too (miniz reads those first): the
  // central directory's offset, and where the ZIP64 record itself starts.
  const size_t eocd64 = zip.rfind(std::string("PK\x06\x06", 4));
  const size_t locator = zip.rfind(std::string("PK\x06\x07", 4));
  if (eocd64 != std::string::npos && locator != std::string::npos) {
    put64(zip, eocd64 + 48, u64(zip, eocd64 + 48) - cut);
    put64(zip, locator + 8, u64(zip, locator + 8) - cut);
  }
  put32(zip, r.local + 18, keep);
  put32(zip, r.local + 22, keep);
  zip.erase(r.data + keep, cut);
  return zip;
}

class DamagedPolicyTest : public test::TempDirTest {
 protected:
  void SetUp() override {
    test::TempDirTest::SetUp();
    torch::set_num_threads(1);
  }

  std::string save(const std::string& name, const std::string& bytes) {
    const std::string p = path(name);
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }

  // eval and plan on `policy` both exit 2 and name the file and `reason`.
  void expect_refused(const std::string& policy, const std::string& reason) {
    SCOPED_TRACE(policy + ": " + reason);
    const test::RunResult eval =
        test::run_command({kBinary, "eval", "--method", "graphprox", "--policy", policy, "--config",
                           kConfig, "--episodes", "1", "--max-steps", "5"});
    EXPECT_EQ(eval.status, 2) << eval.output;
    EXPECT_TRUE(contains(eval.output, policy)) << eval.output;
    EXPECT_TRUE(contains(eval.output, reason)) << eval.output;
    const test::RunResult plan =
        test::run_command({kBinary, "plan", "--method", "graphprox", "--policy", policy, "--config",
                           kConfig, "--max-steps", "5", "--out", path("plan.json")});
    EXPECT_EQ(plan.status, 2) << plan.output;
    EXPECT_TRUE(contains(plan.output, reason)) << plan.output;
  }

  // The policy file's dict, edited by `edit` and saved as `name`.
  std::string edited(const std::string& name,
                     const std::function<void(c10::impl::GenericDict&)>& edit) {
    const std::string bytes = slurp(kPolicy);
    c10::impl::GenericDict root =
        torch::pickle_load(std::vector<char>(bytes.begin(), bytes.end())).toGenericDict();
    edit(root);
    const std::vector<char> out = torch::pickle_save(root);
    return save(name, std::string(out.data(), out.size()));
  }
};

TEST_F(DamagedPolicyTest, TheIntactFileRuns) {
  const test::RunResult r =
      test::run_command({kBinary, "eval", "--method", "graphprox", "--policy", kPolicy, "--config",
                         kConfig, "--episodes", "1", "--max-steps", "5"});
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST_F(DamagedPolicyTest, ARecordCutShortIsRefused) {
  const std::string zip = slurp(kPolicy);
  const std::vector<ZipRecord> records = zip_records(zip);
  ASSERT_GT(records.size(), 10u);
  // The largest record is "weights_proto" (the whole network), which
  // segfaulted: its declared length reached ParseFromArray.
  const ZipRecord largest = *std::max_element(
      records.begin(), records.end(), [](const auto& a, const auto& b) { return a.size < b.size; });
  expect_refused(save("short.pt", truncate_record(zip, largest, largest.size / 2)),
                 "truncated or damaged");
  // Every other tensor record too (state dict, probe), cut to half its size.
  int tensors = 0;
  for (const ZipRecord& r : records) {
    if (r.name.find("/data/") == std::string::npos || r.size < 8 || r.name == largest.name)
      continue;
    ++tensors;
    SCOPED_TRACE(r.name);
    const std::string file = save("cut.pt", truncate_record(zip, r, r.size / 2));
    const test::RunResult eval =
        test::run_command({kBinary, "eval", "--method", "graphprox", "--policy", file, "--config",
                           kConfig, "--episodes", "1", "--max-steps", "1"});
    EXPECT_EQ(eval.status, 2) << eval.output;
    EXPECT_TRUE(contains(eval.output, file)) << eval.output;
  }
  EXPECT_GT(tensors, 10);
}

TEST_F(DamagedPolicyTest, AlteredWeightsAreRefusedByTheProbe) {
  // Both copies of the weights changed alike and still finite: only the
  // probe can tell.
  const std::string file = edited("weights.pt", [](c10::impl::GenericDict& root) {
    const torch::Tensor blob = root.at("weights_proto").toTensor();
    graphprox::proto::PolicyWeights w;
    ASSERT_TRUE(w.ParseFromArray(blob.data_ptr(), static_cast<int>(blob.numel())));
    graphprox::proto::NamedTensor* t = w.mutable_tensors(0);
    std::string data = t->data();
    for (size_t i = 0; i + 4 <= data.size(); i += 4) {
      float f;
      std::memcpy(&f, &data[i], 4);
      f = f * 1.5f + 0.25f;
      std::memcpy(&data[i], &f, 4);
    }
    t->set_data(data);
    const std::string bytes = w.SerializeAsString();
    root.insert_or_assign("weights_proto",
                          torch::from_blob(const_cast<char*>(bytes.data()),
                                           {static_cast<int64_t>(bytes.size())}, torch::kUInt8)
                              .clone());
    auto state = root.at("state_dict").toGenericDict();
    const std::vector<int64_t> shape(t->shape().begin(), t->shape().end());
    state.insert_or_assign(
        t->name(),
        torch::from_blob(const_cast<char*>(t->data().data()), shape, torch::kFloat32).clone());
  });
  expect_refused(file, "does not reproduce the file's probe: largest difference");
  const test::RunResult r = test::run_command({kBinary, "eval", "--method", "graphprox", "--policy",
                                               file, "--config", kConfig, "--episodes", "1"});
  EXPECT_TRUE(contains(r.output, "tolerance")) << r.output;
}

TEST_F(DamagedPolicyTest, AlteredProbeIsRefused) {
  const std::string file = edited("probe.pt", [](c10::impl::GenericDict& root) {
    auto probe = root.at("probe").toGenericDict();
    probe.insert_or_assign("values", probe.at("values").toTensor() + 0.01);
  });
  expect_refused(file, "does not reproduce the file's probe");
}

TEST_F(DamagedPolicyTest, OnlyOneCopyOfTheWeightsAlteredIsRefused) {
  const std::string file = edited("state.pt", [](c10::impl::GenericDict& root) {
    auto state = root.at("state_dict").toGenericDict();
    const std::string name = state.begin()->key().toStringRef();
    state.insert_or_assign(name, state.at(name).toTensor() + 1.0);
  });
  expect_refused(file, "differs from the tensor in \"weights_proto\"");
}

TEST_F(DamagedPolicyTest, NonFiniteWeightsAreRefused) {
  const std::string file = edited("nan.pt", [](c10::impl::GenericDict& root) {
    auto state = root.at("state_dict").toGenericDict();
    const std::string name = state.begin()->key().toStringRef();
    torch::Tensor t = state.at(name).toTensor().clone();
    t.view(-1)[0] = std::numeric_limits<float>::quiet_NaN();
    state.insert_or_assign(name, t);
  });
  expect_refused(file, "non-finite");
}

// Found by fuzz/fuzz_policy_file: LibTorch's unpickler threw
// std::out_of_range on this damaged pickle ("internal error", exit 1).
TEST_F(DamagedPolicyTest, ADamagedPickleIsRefused) {
  expect_refused(
      std::string(GRAPHPROX_SOURCE_DIR) + "/fuzz/corpus/policy_file/unpickler-out-of-range.pt",
      "not a GraphProx policy file");
}

}  // namespace
}  // namespace gp
