#pragma once
// SHA-256 (FIPS 180-4), for the job scripts of `mightysim slurm`: a script records the hash of
// the binary it was written for, and each task checks it with coreutils' sha256sum.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace mightysim {

class Sha256 {
 public:
  Sha256();
  void update(const void* data, std::size_t size);
  void update(std::string_view text) { update(text.data(), text.size()); }
  // The digest as 64 lowercase hex digits, as sha256sum prints it. Ends the computation.
  std::string hex_digest();

 private:
  void compress(const std::uint8_t* block);
  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  // bytes hashed so far
};

std::string sha256_hex(std::string_view data);
// Hashes a file in pieces; InputError naming it when it cannot be read.
std::string sha256_file_hex(const std::filesystem::path& path);

}  // namespace mightysim
