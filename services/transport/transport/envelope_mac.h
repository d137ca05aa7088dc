// The message authentication code of an envelope: HMAC-SHA256 with the run's secret over
// everything a reader trusts of a sample (run id, case, instance, sender, step, topic, payload),
// so that a sample is taken only from a process that holds the run's secret.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "transport/run_secret.h"

namespace pdsim::transport {

struct EnvelopeFields {
  std::string_view run_id;
  uint32_t case_id = 0;
  std::string_view instance;
  std::string_view sender;
  uint64_t step = 0;
  std::string_view topic;
  std::string_view payload;
};

inline constexpr size_t kEnvelopeMacSize = 32;
using EnvelopeMac = std::array<uint8_t, kEnvelopeMacSize>;

EnvelopeMac envelope_mac(const RunSecret& secret, const EnvelopeFields& fields);

enum class MacVerdict { kValid, kMissing, kWrong };
// Compares in constant time; an empty `mac` is kMissing, any other mismatch kWrong.
MacVerdict check_envelope_mac(const RunSecret& secret, const EnvelopeFields& fields,
                              const uint8_t* mac, size_t size);
// "missing", "wrong" (for log lines).
const char* verdict_name(MacVerdict verdict);

}  // namespace pdsim::transport
