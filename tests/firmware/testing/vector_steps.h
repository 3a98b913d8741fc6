// The replay steps that the converters next to the vector tests
// (canopen/vectors_to_steps.py, app/app_vectors.py) write from the protocol
// frame vectors (protocol/vectors/*.jsonl), one step a line, so that the
// C++ tests need no JSON reader:
//
//   vector NAME NODE [GIVEN...]  a vector starts (GIVEN: what the converter
//                                puts there, e.g. the NMT state)
//   skip REASON...               the vector is not replayed here, and why
//   host ID HEX                  a host->node frame ("-": no data bytes)
//   expect ID HEX AFTER WITHIN [MASK]
//                                a node->host frame ("*": any data), AFTER
//                                and WITHIN ms after the previous frame (-1:
//                                unset), MASK the bits that count
//   ...                          the suite's own steps
//   end
//
// Both replays read the file, the host and expect steps, and find the
// expected frames among those sent the same way; each times them and
// reads the rest of its steps against its own harness.
#ifndef CDRA_TESTS_FIRMWARE_TESTING_VECTOR_STEPS_H_
#define CDRA_TESTS_FIRMWARE_TESTING_VECTOR_STEPS_H_

#include <gtest/gtest.h>

#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <istream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "can_hex.h"
#include "fake_hal.h"

namespace cdra::testing {

struct Vector {
  std::string name;
  int node = 1;
  std::string given;  // the rest of the "vector" line
  std::string skip;   // why it is not replayed; empty: replayed
  std::vector<std::string> steps;
};

// Names the vector in gtest's messages instead of dumping its bytes.
inline void PrintTo(const Vector& v, std::ostream* os) { *os << v.name; }

// The vectors in a step file; none if it cannot be read (the suites guard
// against that with a count).
inline std::vector<Vector> LoadVectors(const std::string& path) {
  std::vector<Vector> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string op;
    words >> op;
    if (op == "vector") {
      out.emplace_back();
      words >> out.back().name >> out.back().node >> std::ws;
      std::getline(words, out.back().given);
    } else if (out.empty() || op == "end") {
      continue;
    } else if (op == "skip") {
      std::getline(words >> std::ws, out.back().skip);
    } else {
      out.back().steps.push_back(line);
    }
  }
  return out;
}

// The vector's name as a test name (gtest allows letters, digits and _).
inline std::string VectorTestName(
    const ::testing::TestParamInfo<Vector>& info) {
  std::string name = info.param.name;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

struct HostStep {
  uint32_t id = 0;
  std::string data;  // hex
};

// The words of a "host" step after the op.
inline HostStep ParseHost(std::istream& words) {
  HostStep s;
  words >> std::hex >> s.id >> s.data >> std::dec;
  if (s.data == "-") s.data.clear();
  return s;
}

struct ExpectStep {
  uint32_t id = 0;
  std::string data;  // hex; "*": any
  int after_ms = -1;
  int within_ms = -1;
  std::string mask;  // hex; empty: every bit counts
};

// The words of an "expect" step after the op.
inline ExpectStep ParseExpect(std::istream& words) {
  ExpectStep e;
  words >> std::hex >> e.id >> e.data >> std::dec >> e.after_ms >>
      e.within_ms >> e.mask;
  if (e.data == "-") e.data.clear();
  return e;
}

// `hex` with the bits `mask` clears cleared; bytes past the mask are kept.
inline std::string Masked(std::string hex, const std::string& mask) {
  for (size_t i = 0; i + 1 < hex.size() && i + 1 < mask.size(); i += 2) {
    const unsigned v = std::stoul(hex.substr(i, 2), nullptr, 16) &
                       std::stoul(mask.substr(i, 2), nullptr, 16);
    char buf[3];
    std::snprintf(buf, sizeof(buf), "%02X", v);
    hex.replace(i, 2, buf);
  }
  return hex;
}

// Whether the frame carries the data the step expects (its id aside).
inline bool Matches(const ExpectStep& e, const hal::CanFrame& frame) {
  return e.data == "*" || Masked(Hex(frame), e.mask) == Masked(e.data, e.mask);
}

// The first frame with this id from sent[*next] on, moving *next past it;
// nullptr, with *next at the end, while there is none. Frames with other
// ids (heartbeats, other PDOs) may come between the expected ones.
inline const SentFrame* NextWithId(const std::vector<SentFrame>& sent,
                                   uint32_t id, size_t* next) {
  for (; *next < sent.size(); ++*next) {
    if (sent[*next].frame.id == id) return &sent[(*next)++];
  }
  return nullptr;
}

}  // namespace cdra::testing

#endif  // CDRA_TESTS_FIRMWARE_TESTING_VECTOR_STEPS_H_
