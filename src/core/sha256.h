#pragma once
// SHA-256 (FIPS 180-4), for content hashes such as golden hash baselines.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace phasespace::core {

/// Incremental SHA-256: update() any number of times, then hex() or digest() once.
class Sha256 {
  public:
    Sha256();
    /// Appends bytes to the message.
    void update(std::span<const std::uint8_t> bytes);
    /// The 32-byte digest of everything appended (the object is spent afterwards).
    std::array<std::uint8_t, 32> digest();
    /// The digest as 64 lower-case hex digits.
    std::string hex();

  private:
    void block(const std::uint8_t* p);
    std::array<std::uint32_t, 8> h_;
    std::array<std::uint8_t, 64> buffer_{};
    std::size_t used_ = 0;
    std::uint64_t length_ = 0;  ///< bytes appended
};

/// SHA-256 of `bytes` as 64 lower-case hex digits.
std::string sha256_hex(std::span<const std::uint8_t> bytes);

}  // namespace phasespace::core
