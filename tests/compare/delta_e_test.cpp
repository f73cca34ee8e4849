#include "compare/delta_e.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "compare/compare.h"

namespace phasespace::compare {
namespace {

using io::Image;

struct SharmaPair {
    Lab p, q;
    double delta_e;
};

/// Table 1 of Sharma, Wu, Dalal, "The CIEDE2000 color-difference formula: implementation notes,
/// supplementary test data, and mathematical observations", Color Res. Appl. 30 (2005).
constexpr SharmaPair kSharma[] = {
    {{50.0000, 2.6772, -79.7751}, {50.0000, 0.0000, -82.7485}, 2.0425},
    {{50.0000, 3.1571, -77.2803}, {50.0000, 0.0000, -82.7485}, 2.8615},
    {{50.0000, 2.8361, -74.0200}, {50.0000, 0.0000, -82.7485}, 3.4412},
    {{50.0000, -1.3802, -84.2814}, {50.0000, 0.0000, -82.7485}, 1.0000},
    {{50.0000, -1.1848, -84.8006}, {50.0000, 0.0000, -82.7485}, 1.0000},
    {{50.0000, -0.9009, -85.5211}, {50.0000, 0.0000, -82.7485}, 1.0000},
    {{50.0000, 0.0000, 0.0000}, {50.0000, -1.0000, 2.0000}, 2.3669},
    {{50.0000, -1.0000, 2.0000}, {50.0000, 0.0000, 0.0000}, 2.3669},
    {{50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0009}, 7.1792},
    {{50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0010}, 7.1792},
    {{50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0011}, 7.2195},
    {{50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0012}, 7.2195},
    {{50.0000, -0.0010, 2.4900}, {50.0000, 0.0009, -2.4900}, 4.8045},
    {{50.0000, -0.0010, 2.4900}, {50.0000, 0.0010, -2.4900}, 4.8045},
    {{50.0000, -0.0010, 2.4900}, {50.0000, 0.0011, -2.4900}, 4.7461},
    {{50.0000, 2.5000, 0.0000}, {50.0000, 0.0000, -2.5000}, 4.3065},
    {{50.0000, 2.5000, 0.0000}, {73.0000, 25.0000, -18.0000}, 27.1492},
    {{50.0000, 2.5000, 0.0000}, {61.0000, -5.0000, 29.0000}, 22.8977},
    {{50.0000, 2.5000, 0.0000}, {56.0000, -27.0000, -3.0000}, 31.9030},
    {{50.0000, 2.5000, 0.0000}, {58.0000, 24.0000, 15.0000}, 19.4535},
    {{50.0000, 2.5000, 0.0000}, {50.0000, 3.1736, 0.5854}, 1.0000},
    {{50.0000, 2.5000, 0.0000}, {50.0000, 3.2972, 0.0000}, 1.0000},
    {{50.0000, 2.5000, 0.0000}, {50.0000, 1.8634, 0.5757}, 1.0000},
    {{50.0000, 2.5000, 0.0000}, {50.0000, 3.2592, 0.3350}, 1.0000},
    {{60.2574, -34.0099, 36.2677}, {60.4626, -34.1751, 39.4387}, 1.2644},
    {{63.0109, -31.0961, -5.8663}, {62.8187, -29.7946, -4.0864}, 1.2630},
    {{61.2901, 3.7196, -5.3901}, {61.4292, 2.2480, -4.9620}, 1.8731},
    {{35.0831, -44.1164, 3.7933}, {35.0232, -40.0716, 1.5901}, 1.8645},
    {{22.7233, 20.0904, -46.6940}, {23.0331, 14.9730, -42.5619}, 2.0373},
    {{36.4612, 47.8580, 18.3852}, {36.2715, 50.5065, 21.2231}, 1.4146},
    {{90.8027, -2.0831, 1.4410}, {91.1528, -1.6435, 0.0447}, 1.4441},
    {{90.9257, -0.5406, -0.9208}, {88.6381, -0.8985, -0.7239}, 1.5381},
    {{6.7747, -0.2908, -2.4247}, {5.8714, -0.0985, -2.2286}, 0.6377},
    {{2.0776, 0.0795, -1.1350}, {0.9033, -0.0636, -0.5514}, 0.9082},
};

TEST(Ciede2000, MatchesSharmasThirtyFourTestPairs) {
    static_assert(std::size(kSharma) == 34);
    for (std::size_t i = 0; i < std::size(kSharma); ++i) {
        const SharmaPair& s = kSharma[i];
        // the table gives 4 decimals
        EXPECT_NEAR(ciede2000(s.p, s.q), s.delta_e, 0.5e-4) << "pair " << i + 1;
        EXPECT_NEAR(ciede2000(s.q, s.p), s.delta_e, 0.5e-4) << "pair " << i + 1 << " swapped";
    }
}

TEST(Ciede2000, OfAColourWithItselfIsZero) {
    EXPECT_EQ(ciede2000({50, 10, -20}, {50, 10, -20}), 0.0);
    EXPECT_EQ(ciede2000({0, 0, 0}, {0, 0, 0}), 0.0);
}

TEST(Ciede2000, SrgbPairsMatchScikitImage) {
    // skimage.color.deltaE_ciede2000(rgb2lab(...)), from tests/compare/skimage_reference.py
    std::ifstream in(std::string(PHASESPACE_SOURCE_DIR) + "/tests/compare/skimage/expected.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    ASSERT_GE(j["delta_e"].size(), 5u);
    for (const nlohmann::json& c : j["delta_e"]) {
        const auto rgb = [](const nlohmann::json& v) {
            return std::array<std::uint8_t, 3>{v[0].get<std::uint8_t>(), v[1].get<std::uint8_t>(),
                                               v[2].get<std::uint8_t>()};
        };
        const auto a = rgb(c["a"]), b = rgb(c["b"]);
        const Lab la = srgb_to_lab(a[0], a[1], a[2]), lb = srgb_to_lab(b[0], b[1], b[2]);
        EXPECT_NEAR(la.l, c["lab_a"][0].get<double>(), 1e-9) << c.dump();
        EXPECT_NEAR(la.a, c["lab_a"][1].get<double>(), 1e-9) << c.dump();
        EXPECT_NEAR(la.b, c["lab_a"][2].get<double>(), 1e-9) << c.dump();
        EXPECT_NEAR(ciede2000(la, lb), c["delta_e"].get<double>(), 1e-9) << c.dump();
        // and through the images
        const Image ia(1, 1, {a[0], a[1], a[2], 255}), ib(1, 1, {b[0], b[1], b[2], 255});
        EXPECT_NEAR(delta_e(ia, ib, 1.0).max, c["delta_e"].get<double>(), 1e-9) << c.dump();
    }
}

TEST(DeltaE, CountsThePixelsAboveTheBoundAndComposesOverWhite) {
    Image a(4, 3, {200, 100, 50, 255}), b = a;
    b.set(0, 0, {200, 100, 52, 255});  // a small change
    b.set(3, 2, {20, 200, 250, 255});  // a large one
    b.set(1, 1, {200, 100, 50, 254});  // alpha: over white, nearly the same colour
    const DeltaEStats s = delta_e(a, b, 2.3);
    EXPECT_EQ(s.above, 1);
    EXPECT_NEAR(s.max, ciede2000(srgb_to_lab(200, 100, 50), srgb_to_lab(20, 200, 250)), 1e-12);
    // fully transparent pixels of any colour are white
    const Image t1(2, 2, {0, 0, 0, 0}), t2(2, 2, {255, 0, 0, 0});
    EXPECT_EQ(delta_e(t1, t2, 0.0).max, 0.0);
    // ignored pixels are left out; thread counts agree
    std::vector<std::uint8_t> ignore(12, 0);
    ignore[11] = 1;
    EXPECT_EQ(delta_e(a, b, 2.3, ignore).above, 0);
    EXPECT_EQ(delta_e(a, b, 2.3, {}, 3).max, s.max);
}

TEST(DeltaE, MaxDeltaEIsAVerdictOfItsOwn) {
    Image a(8, 8, {120, 120, 120, 255}), b = a;
    b.set(2, 3, {122, 120, 120, 255});  // one pixel, Delta E about 0.7
    CompareParams params;
    params.max_delta_e = 2.3;
    CompareResult r = compare_images(a, b, params);
    ASSERT_TRUE(r.delta_e_max);
    EXPECT_LT(*r.delta_e_max, 2.3);
    EXPECT_EQ(r.delta_e_pixels, 0);
    EXPECT_TRUE(r.pass);
    params.max_delta_e = 0.1;
    r = compare_images(a, b, params);
    EXPECT_FALSE(r.pass);
    EXPECT_EQ(r.delta_e_pixels, 1);
    // not asked for: not computed
    EXPECT_FALSE(compare_images(a, b, {}).delta_e_max);
}

}  // namespace
}  // namespace phasespace::compare
