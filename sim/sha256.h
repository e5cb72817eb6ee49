#pragma once
// SHA-256 (FIPS 180-4) of bytes or a file, as lowercase hex: the manifest's content hashes. Computed
// by OpenSSL's libcrypto (EVP), which stays private to this module.

#include <memory>
#include <string>
#include <string_view>

namespace eyecatch::sim {

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void Update(std::string_view bytes);
  std::string HexDigest();  // finishes; the object is spent afterwards

 private:
  struct Context;  // OpenSSL's digest context
  std::unique_ptr<Context> context_;
};

std::string Sha256Hex(std::string_view bytes);
// Throws InputError naming the path when it cannot be read.
std::string Sha256File(const std::string& path);

}  // namespace eyecatch::sim
