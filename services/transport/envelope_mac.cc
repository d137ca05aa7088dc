#include "transport/envelope_mac.h"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <string>

#include "transport/errors.h"

namespace pdsim::transport {
namespace {

// The fields in one unambiguous byte string: each field's length before it, integers as fixed
// width little-endian, a version tag first (a later layout gets another tag).
void put_integer(std::string& out, uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out += static_cast<char>((value >> (8 * i)) & 0xff);
}

void put_text(std::string& out, std::string_view text) {
  put_integer(out, text.size(), 4);
  out.append(text.data(), text.size());
}

std::string authenticated_bytes(const EnvelopeFields& f) {
  std::string out = "pdsim envelope mac 1";
  out.reserve(out.size() + 64 + f.run_id.size() + f.instance.size() + f.sender.size() + f.topic.size() +
              f.payload.size());
  put_text(out, f.run_id);
  put_integer(out, f.case_id, 4);
  put_text(out, f.instance);
  put_text(out, f.sender);
  put_integer(out, f.step, 8);
  put_text(out, f.topic);
  put_text(out, f.payload);
  return out;
}

}  // namespace

EnvelopeMac envelope_mac(const RunSecret& secret, const EnvelopeFields& fields) {
  const std::string bytes = authenticated_bytes(fields);
  EnvelopeMac mac{};
  unsigned int size = 0;
  if (HMAC(EVP_sha256(), secret.data(), static_cast<int>(secret.size()), reinterpret_cast<const unsigned char*>(bytes.data()),
           bytes.size(), mac.data(), &size) == nullptr ||
      size != mac.size())
    throw TransportError("HMAC-SHA256 failed (OpenSSL's libcrypto)");
  return mac;
}

MacVerdict check_envelope_mac(const RunSecret& secret, const EnvelopeFields& fields, const uint8_t* mac,
                              size_t size) {
  if (size == 0) return MacVerdict::kMissing;
  if (size != kEnvelopeMacSize) return MacVerdict::kWrong;
  const EnvelopeMac expected = envelope_mac(secret, fields);
  return CRYPTO_memcmp(expected.data(), mac, kEnvelopeMacSize) == 0 ? MacVerdict::kValid : MacVerdict::kWrong;
}

const char* verdict_name(MacVerdict verdict) {
  switch (verdict) {
    case MacVerdict::kValid: return "valid";
    case MacVerdict::kMissing: return "missing";
    default: return "wrong";
  }
}

}  // namespace pdsim::transport
