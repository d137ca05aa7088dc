#include "transport/envelope_mac.h"

#include <openssl/core_names.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/params.h>

#include <cstring>

#include "transport/errors.h"

namespace pdsim::transport {
namespace {

// HMAC-SHA256 keyed once per thread and key: OpenSSL's one-shot HMAC() fetches the digest and
// builds a context on every call, which costs several microseconds a message; re-initialising
// a keyed context costs a fraction of that.
class Hmac {
 public:
  Hmac()
      : mac_(EVP_MAC_fetch(nullptr, "HMAC", nullptr)),
        ctx_(mac_ != nullptr ? EVP_MAC_CTX_new(mac_) : nullptr) {}
  ~Hmac() {
    EVP_MAC_CTX_free(ctx_);
    EVP_MAC_free(mac_);
  }
  Hmac(const Hmac&) = delete;
  Hmac& operator=(const Hmac&) = delete;

  void start(const RunSecret& key) {
    bool ok = ctx_ != nullptr;
    if (ok && keyed_ && key == key_) {
      ok = EVP_MAC_init(ctx_, nullptr, 0, nullptr) == 1;  // the same key again
    } else if (ok) {
      char digest[] = "SHA256";
      const OSSL_PARAM params[] = {
          OSSL_PARAM_construct_utf8_string(OSSL_MAC_PARAM_DIGEST, digest, 0),
          OSSL_PARAM_construct_end()};
      ok = EVP_MAC_init(ctx_, key.data(), key.size(), params) == 1;
      keyed_ = ok;
      key_ = key;
    }
    if (!ok) throw TransportError("HMAC-SHA256 is not available (OpenSSL's libcrypto)");
  }

  void add(const void* data, size_t size) {
    if (size > 0 && EVP_MAC_update(ctx_, static_cast<const unsigned char*>(data), size) != 1)
      throw TransportError("HMAC-SHA256 failed (OpenSSL's libcrypto)");
  }

  EnvelopeMac finish() {
    EnvelopeMac out{};
    size_t size = 0;
    if (EVP_MAC_final(ctx_, out.data(), &size, out.size()) != 1 || size != out.size())
      throw TransportError("HMAC-SHA256 failed (OpenSSL's libcrypto)");
    return out;
  }

 private:
  EVP_MAC* mac_;
  EVP_MAC_CTX* ctx_;
  bool keyed_ = false;
  RunSecret key_{};
};

// The fields as one unambiguous byte string: a version tag, then each field, integers as fixed
// width little-endian and each text after its length (4 bytes), so that no two envelopes give
// the same bytes.
void add_integer(Hmac& h, uint64_t value, int bytes) {
  unsigned char le[8];
  for (int i = 0; i < bytes; ++i) le[i] = static_cast<unsigned char>((value >> (8 * i)) & 0xff);
  h.add(le, static_cast<size_t>(bytes));
}

void add_text(Hmac& h, std::string_view text) {
  add_integer(h, text.size(), 4);
  h.add(text.data(), text.size());
}

}  // namespace

EnvelopeMac envelope_mac(const RunSecret& secret, const EnvelopeFields& f) {
  static thread_local Hmac hmac;
  static constexpr char kTag[] = "pdsim envelope mac 1";
  hmac.start(secret);
  hmac.add(kTag, sizeof kTag - 1);
  add_text(hmac, f.run_id);
  add_integer(hmac, f.case_id, 4);
  add_text(hmac, f.instance);
  add_text(hmac, f.sender);
  add_integer(hmac, f.step, 8);
  add_text(hmac, f.topic);
  add_text(hmac, f.payload);
  return hmac.finish();
}

MacVerdict check_envelope_mac(const RunSecret& secret, const EnvelopeFields& fields,
                              const uint8_t* mac, size_t size) {
  if (size == 0) return MacVerdict::kMissing;
  if (size != kEnvelopeMacSize) return MacVerdict::kWrong;
  const EnvelopeMac expected = envelope_mac(secret, fields);
  return CRYPTO_memcmp(expected.data(), mac, kEnvelopeMacSize) == 0 ? MacVerdict::kValid
                                                                    : MacVerdict::kWrong;
}

const char* verdict_name(MacVerdict verdict) {
  switch (verdict) {
    case MacVerdict::kValid:
      return "valid";
    case MacVerdict::kMissing:
      return "missing";
    default:
      return "wrong";
  }
}

}  // namespace pdsim::transport
