// Replays the protocol frame vectors (protocol/vectors/*.jsonl, converted by
// vectors_to_steps.py) against a Node over the real dictionary: each
// host->node frame in, the expected node->host frames out, in order and
// within the vector's time windows.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "cdra/canopen/generated/cdra_od.h"
#include "node_harness.h"
#include "vector_steps.h"

namespace cdra::canopen {
namespace {

using testing::Bytes;
using testing::ExpectStep;
using testing::Hex;
using testing::HostStep;
using testing::NodeHarness;
using testing::Vector;

constexpr uint32_t kDefaultWaitMs = 3000;  // no "within": any time, up to this

class Replay {
 public:
  explicit Replay(const Vector& v) : v_(v), h_(static_cast<uint8_t>(v.node)) {}

  void Run() {
    const std::string& nmt = v_.given;  // vectors_to_steps.py puts it there
    if (nmt == "boot_up") {
      h_.node.Start();  // the vector starts with the boot-up message
    } else if (nmt == "pre_operational") {
      h_.BootInto(NmtState::kPreOperational);
    } else if (nmt == "operational") {
      h_.BootInto(NmtState::kOperational);
    } else if (nmt == "stopped") {
      h_.BootInto(NmtState::kStopped);
    } else {
      FAIL() << "unknown given state " << nmt;
    }
    last_us_ = h_.clock.now_us;
    for (const std::string& step : v_.steps) {
      SCOPED_TRACE(step);
      Step(step);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }

 private:
  void Step(const std::string& step) {
    std::istringstream w(step);
    std::string op;
    w >> op;
    if (op == "preset" || op == "check") {
      unsigned index = 0, sub = 0;
      std::string hex;
      w >> std::hex >> index >> std::dec >> sub >> hex;
      const OdEntry* e = h_.node.od().Find(static_cast<uint16_t>(index),
                                           static_cast<uint8_t>(sub));
      ASSERT_NE(e, nullptr);
      const std::vector<uint8_t> b = Bytes(hex);
      if (op == "preset") {
        h_.node.od().Store(*e, b.data(), b.size());
      } else {
        EXPECT_EQ(Hex(h_.node.od().Data(*e), e->size), hex);
      }
    } else if (op == "host") {
      const HostStep host = testing::ParseHost(w);
      h_.Receive(host.id, host.data);
      last_us_ = h_.clock.now_us;
    } else if (op == "expect") {
      Expect(testing::ParseExpect(w));
    } else if (op == "raise") {
      unsigned code = 0, bits = 0, item = 0;
      uint32_t value = 0;
      w >> std::hex >> code >> bits >> std::dec >> item >> value;
      h_.node.RaiseError(static_cast<uint16_t>(code),
                         static_cast<uint8_t>(bits), static_cast<uint8_t>(item),
                         value);
    } else if (op == "clear") {
      unsigned code = 0;
      w >> std::hex >> code;
      h_.node.ClearError(static_cast<uint16_t>(code));
    } else if (op == "drop") {
      h_.node.Poll();
      seen_ = h_.port.sent.size();
    } else if (op == "silent") {
      int ms = 0;
      w >> ms;
      h_.Advance(static_cast<uint32_t>(ms));
      for (; seen_ < h_.port.sent.size(); ++seen_) {
        const hal::CanFrame& f = h_.port.sent[seen_].frame;
        EXPECT_EQ(f.id, 0x700u + h_.node.node_id())
            << "unexpected frame " << std::hex << f.id << " " << Hex(f);
      }
    } else {
      FAIL() << "unknown step";
    }
  }

  // The next frame with this id must carry this data, within the step's
  // window (whole ms after the previous frame); frames with other ids may
  // come between.
  void Expect(const ExpectStep& e) {
    const uint32_t wait_ms =
        e.within_ms >= 0 ? static_cast<uint32_t>(e.within_ms) : kDefaultWaitMs;
    for (uint32_t waited = 0;; ++waited) {
      if (const testing::SentFrame* s =
              testing::NextWithId(h_.port.sent, e.id, &seen_)) {
        ASSERT_TRUE(testing::Matches(e, s->frame))
            << "frame " << std::hex << e.id << " carried " << Hex(s->frame);
        const int64_t elapsed_ms =
            static_cast<int64_t>(s->at_us - last_us_) / 1000;
        EXPECT_GE(elapsed_ms, e.after_ms) << "too early";
        if (e.within_ms >= 0) {
          EXPECT_LE(elapsed_ms, e.within_ms) << "too late";
        }
        last_us_ = s->at_us;
        return;
      }
      ASSERT_LT(waited, wait_ms) << "no frame " << std::hex << e.id;
      h_.Advance(1);
    }
  }

  const Vector& v_;
  NodeHarness<od::Dictionary> h_;
  size_t seen_ = 0;
  uint64_t last_us_ = 0;
};

class VectorTest : public ::testing::TestWithParam<Vector> {};

TEST_P(VectorTest, Replays) {
  const Vector& v = GetParam();
  if (!v.skip.empty()) GTEST_SKIP() << "application behaviour: " << v.skip;
  Replay(v).Run();
}

INSTANTIATE_TEST_SUITE_P(
    Protocol, VectorTest,
    ::testing::ValuesIn(testing::LoadVectors(CDRA_VECTOR_STEPS)),
    testing::VectorTestName);

TEST(VectorFile, HasEveryService) {
  // A guard against an empty or unreadable conversion.
  const std::vector<Vector> vectors = testing::LoadVectors(CDRA_VECTOR_STEPS);
  ASSERT_GT(vectors.size(), 50u);
  int replayed = 0;
  for (const Vector& v : vectors) replayed += v.skip.empty() ? 1 : 0;
  EXPECT_GT(replayed, 60);
}

}  // namespace
}  // namespace cdra::canopen
