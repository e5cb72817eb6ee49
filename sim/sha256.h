#pragma once
// SHA-256 (FIPS 180-4) of bytes or a file, as lowercase hex: the manifest's content hashes.

#include <cstdint>
#include <string>
#include <string_view>

namespace eyecatch::sim {

class Sha256 {
 public:
  Sha256();
  void Update(std::string_view bytes);
  std::string HexDigest();  // finishes; the object is spent afterwards

 private:
  void Block(const std::uint8_t* p);
  std::uint32_t h_[8];
  std::uint8_t buffer_[64];
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;
};

std::string Sha256Hex(std::string_view bytes);
// Throws InputError naming the path when it cannot be read.
std::string Sha256File(const std::string& path);

}  // namespace eyecatch::sim
