#include "io/run_deflate.h"

#include <libdeflate.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

namespace phasespace::io {
namespace {

constexpr std::size_t kMinMatch = 3, kMaxMatch = 258, kWindow = 32768;

/// A Huffman code (bits in deflate's order: the code reversed, then any extra bits) and its
/// length in bits.
struct Code {
    std::uint32_t bits = 0;
    std::uint32_t length = 0;
};

std::uint32_t reversed(std::uint32_t code, std::uint32_t length) {
    std::uint32_t r = 0;
    for (std::uint32_t i = 0; i < length; ++i) r |= ((code >> i) & 1u) << (length - 1 - i);
    return r;
}

/// The fixed literal/length code of symbol `s` (RFC 1951, 3.2.6).
Code fixed_symbol(std::uint32_t s) {
    if (s < 144) return {reversed(0x30 + s, 8), 8};
    if (s < 256) return {reversed(0x190 + s - 144, 9), 9};
    if (s < 280) return {reversed(s - 256, 7), 7};
    return {reversed(0xC0 + s - 280, 8), 8};
}

constexpr std::array<std::uint32_t, 29> kLengthBase = {3,  4,  5,  6,   7,   8,   9,   10,  11, 13,
                                                       15, 17, 19, 23,  27,  31,  35,  43,  51, 59,
                                                       67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr std::array<std::uint32_t, 29> kLengthExtra = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                                        2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
constexpr std::array<std::uint32_t, 30> kDistanceBase = {
    1,   2,   3,   4,   5,   7,    9,    13,   17,   25,   33,   49,   65,    97,    129,
    193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};

/// The codes of every literal byte and every match length, built once.
struct FixedTables {
    std::array<Code, 256> literal;
    std::array<Code, kMaxMatch + 1> length;  ///< symbol code + extra bits, for 3 ... 258
    Code end;
    FixedTables() {
        for (std::uint32_t v = 0; v < 256; ++v) literal[v] = fixed_symbol(v);
        for (std::uint32_t len = kMinMatch; len <= kMaxMatch; ++len) {
            std::size_t i = kLengthBase.size() - 1;
            while (kLengthBase[i] > len) --i;
            const Code c = fixed_symbol(257 + static_cast<std::uint32_t>(i));
            length[len] = {c.bits | ((len - kLengthBase[i]) << c.length),
                           c.length + kLengthExtra[i]};
        }
        end = fixed_symbol(256);
    }
};

/// The fixed code of distance `d` (1 ... 32768) with its extra bits.
Code distance_code(std::uint32_t d) {
    std::uint32_t i = kDistanceBase.size() - 1;
    while (kDistanceBase[i] > d) --i;
    const std::uint32_t extra = i < 4 ? 0 : i / 2 - 1;
    return {reversed(i, 5) | ((d - kDistanceBase[i]) << 5), 5 + extra};
}

/// Bits packed least significant first, flushed to bytes a word at a time.
class BitWriter {
  public:
    explicit BitWriter(std::uint8_t* out) : out_(out) {}
    void put(std::uint32_t bits, std::uint32_t length) {
        acc_ |= std::uint64_t{bits} << count_;
        count_ += length;
        if (count_ >= 32) {
            const auto word = static_cast<std::uint32_t>(acc_);
            for (int i = 0; i < 4; ++i) out_[i] = static_cast<std::uint8_t>(word >> (8 * i));
            out_ += 4, acc_ >>= 32, count_ -= 32;
        }
    }
    /// Writes the bits left, padded with zeros to a byte; returns the end of the output.
    std::uint8_t* flush() {
        while (count_ > 0) {
            *out_++ = static_cast<std::uint8_t>(acc_);
            acc_ >>= 8;
            count_ = count_ > 8 ? count_ - 8 : 0;
        }
        return out_;
    }

  private:
    std::uint8_t* out_;
    std::uint64_t acc_ = 0;
    std::uint32_t count_ = 0;
};

/// How many bytes from `a` equal those from `b`, at most `limit`.
std::size_t match_length(const std::uint8_t* a, const std::uint8_t* b, std::size_t limit) {
    std::size_t n = 0;
    while (n + 8 <= limit) {
        std::uint64_t x, y;
        std::memcpy(&x, a + n, 8);
        std::memcpy(&y, b + n, 8);
        if (x != y) {
            if constexpr (std::endian::native == std::endian::little)
                return n + static_cast<std::size_t>(std::countr_zero(x ^ y)) / 8;
            break;
        }
        n += 8;
    }
    while (n < limit && a[n] == b[n]) ++n;
    return n;
}

}  // namespace

std::size_t run_deflate_bound(std::size_t raw) { return 2 + raw + raw / 8 + 16 + 4; }

std::size_t run_deflate_zlib(const std::uint8_t* raw, std::size_t raw_size, std::size_t pixel_bytes,
                             std::size_t row_bytes, std::uint8_t* out) {
    static const FixedTables tables;
    out[0] = 0x78, out[1] = 0x01;  // deflate, 32 KiB window; (0x78 * 256 + 0x01) % 31 == 0
    BitWriter bits(out + 2);
    bits.put(1 | (1 << 1), 3);  // BFINAL, BTYPE = 01 (fixed Huffman codes)
    const std::size_t left = std::clamp<std::size_t>(pixel_bytes, 1, 8);
    const std::size_t up = row_bytes <= kWindow ? row_bytes : 0;
    const Code left_code = distance_code(static_cast<std::uint32_t>(left));
    const Code up_code = up > 0 ? distance_code(static_cast<std::uint32_t>(up)) : Code{};
    std::size_t i = 0;
    while (i < raw_size) {
        const std::size_t limit = std::min(kMaxMatch, raw_size - i);
        const std::size_t by_left = i >= left ? match_length(raw + i, raw + i - left, limit) : 0;
        const std::size_t by_up =
            up > 0 && i >= up && by_left < limit ? match_length(raw + i, raw + i - up, limit) : 0;
        const std::size_t n = std::max(by_left, by_up);
        if (n < kMinMatch) {
            const Code c = tables.literal[raw[i]];
            bits.put(c.bits, c.length);
            ++i;
            continue;
        }
        const Code len = tables.length[n];
        const Code dist = by_up > by_left ? up_code : left_code;
        bits.put(len.bits, len.length);
        bits.put(dist.bits, dist.length);
        i += n;
    }
    bits.put(tables.end.bits, tables.end.length);
    std::uint8_t* end = bits.flush();
    const std::uint32_t adler = libdeflate_adler32(1, raw, raw_size);
    for (int k = 3; k >= 0; --k) *end++ = static_cast<std::uint8_t>(adler >> (8 * k));
    return static_cast<std::size_t>(end - out);
}

}  // namespace phasespace::io
