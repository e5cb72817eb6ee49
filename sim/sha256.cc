#include "sim/sha256.h"

#include <openssl/evp.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "core/error.h"

namespace eyecatch::sim {

namespace {
// A digest call that fails means libcrypto itself is broken (out of memory, no SHA-256 provider):
// an invariant, not the user's input.
void Require(int ok, const char* call) {
  if (ok != 1) {
    std::fprintf(stderr, "eyecatch: OpenSSL %s failed\n", call);
    std::abort();
  }
}
}  // namespace

struct Sha256::Context {
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  bool finished = false;
  ~Context() { EVP_MD_CTX_free(ctx); }
};

Sha256::Sha256() : context_(std::make_unique<Context>()) {
  Require(context_->ctx != nullptr, "EVP_MD_CTX_new");
  Require(EVP_DigestInit_ex(context_->ctx, EVP_sha256(), nullptr), "EVP_DigestInit_ex");
}

Sha256::~Sha256() = default;

void Sha256::Update(std::string_view bytes) {
  if (context_->finished) std::abort();  // spent: HexDigest() was called
  Require(EVP_DigestUpdate(context_->ctx, bytes.data(), bytes.size()), "EVP_DigestUpdate");
}

std::string Sha256::HexDigest() {
  if (context_->finished) std::abort();
  context_->finished = true;
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  Require(EVP_DigestFinal_ex(context_->ctx, digest, &size), "EVP_DigestFinal_ex");
  std::string hex(2 * size, '0');
  constexpr char kDigits[] = "0123456789abcdef";
  for (unsigned int i = 0; i < size; ++i) {
    hex[2 * i] = kDigits[digest[i] >> 4];
    hex[2 * i + 1] = kDigits[digest[i] & 0xf];
  }
  return hex;
}

std::string Sha256Hex(std::string_view bytes) {
  Sha256 s;
  s.Update(bytes);
  return s.HexDigest();
}

std::string Sha256File(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot read the file");
  Sha256 s;
  static thread_local char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    s.Update(std::string_view(buf, static_cast<std::size_t>(in.gcount())));
  }
  if (in.bad()) throw InputError(path, "", "cannot read the file");
  return s.HexDigest();
}

}  // namespace eyecatch::sim
