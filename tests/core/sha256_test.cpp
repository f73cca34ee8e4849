#include "core/sha256.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace phasespace::core {
namespace {

std::string hash_of(const std::string& s) {
    return sha256_hex({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()});
}

TEST(Sha256, GivesTheFips180TestVectors) {
    EXPECT_EQ(hash_of(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(hash_of("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(hash_of("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    EXPECT_EQ(hash_of(std::string(1000000, 'a')),
              "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PiecesGiveTheHashOfTheWhole) {
    std::vector<std::uint8_t> bytes(1000);
    for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = std::uint8_t(i * 7 + 3);
    const std::string whole = sha256_hex(bytes);
    for (const std::size_t cut : {1u, 55u, 56u, 63u, 64u, 65u, 999u}) {
        Sha256 h;
        h.update(std::span(bytes).first(cut));
        h.update(std::span(bytes).subspan(cut));
        EXPECT_EQ(h.hex(), whole) << cut;
    }
}

}  // namespace
}  // namespace phasespace::core
