// The polyline preparation stages of render/path.h, each on hand-made points with exact
// expected outputs, and chained as the Canvas chains them.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "render/path.h"

namespace phasespace::render {
namespace {

using Runs = std::vector<std::pair<std::size_t, std::size_t>>;
using Points = std::vector<glm::vec2>;

constexpr float nan = std::numeric_limits<float>::quiet_NaN();
constexpr float inf = std::numeric_limits<float>::infinity();

Runs finite_runs(const Points& points) {
    Runs runs;
    for_each_finite_run(points, [&](std::size_t b, std::size_t e) { runs.emplace_back(b, e); });
    return runs;
}

std::vector<Points> clipped(const Points& points, glm::vec2 lo = {0, 0}, glm::vec2 hi = {10, 10}) {
    std::vector<Points> pieces;
    clip_to_box(points, lo, hi, [&](std::span<const glm::vec2> piece) {
        pieces.emplace_back(piece.begin(), piece.end());
    });
    return pieces;
}

/// merge_close's output as (x, y, arc), with the source index of each vertex in `sources`.
std::vector<PathVertex> merged(const Points& points, float scale = 1,
                               std::vector<std::size_t>* sources = nullptr) {
    std::vector<PathVertex> out;
    merge_close(points, scale, 0.5f, out, [&](std::size_t k, glm::vec2 pos, float arc) {
        if (sources) sources->push_back(k);
        return PathVertex{pos, 0xff000000u, arc};
    });
    return out;
}

/// A run along `points` with arc lengths 0, 1, 2, ... and the given colours (black if none).
std::vector<PathVertex> run(const Points& points, std::vector<std::uint32_t> colors = {}) {
    std::vector<PathVertex> out;
    for (std::size_t k = 0; k < points.size(); ++k) {
        out.push_back({points[k], colors.empty() ? 0xff000000u : colors[k], static_cast<float>(k)});
    }
    return out;
}

Points positions(std::span<const PathVertex> vertices) {
    Points out;
    for (const PathVertex& v : vertices) out.push_back(v.pos);
    return out;
}

TEST(FiniteRuns, NanInTheMiddleSplitsTheLineInTwo) {
    EXPECT_EQ(finite_runs({{0, 0}, {1, 1}, {nan, 0}, {2, 2}, {3, 3}}), (Runs{{0, 2}, {3, 5}}));
}

TEST(FiniteRuns, OneNonFiniteCoordinateIsEnoughAndNoRunIsEmpty) {
    EXPECT_EQ(finite_runs({{inf, 0}, {0, 0}, {1, nan}, {nan, nan}, {2, 2}, {0, -inf}}),
              (Runs{{1, 2}, {4, 5}}));
    EXPECT_EQ(finite_runs({{nan, nan}, {inf, 1}}), Runs{});
    EXPECT_EQ(finite_runs({}), Runs{});
    EXPECT_EQ(finite_runs({{4, 5}}), (Runs{{0, 1}}));
}

TEST(ClipToBox, SegmentLeavingTheBoxIsCutOnTheEdge) {
    EXPECT_EQ(clipped({{5, 5}, {15, 5}}), (std::vector<Points>{{{5, 5}, {10, 5}}}));
    EXPECT_EQ(clipped({{5, 5}, {15, 10}}), (std::vector<Points>{{{5, 5}, {10, 7.5f}}}));
    EXPECT_EQ(clipped({{5, 5}, {5, -5}}), (std::vector<Points>{{{5, 5}, {5, 0}}}));
}

TEST(ClipToBox, SegmentCrossingTheBoxIsCutAtBothEdges) {
    EXPECT_EQ(clipped({{-5, 5}, {15, 5}}), (std::vector<Points>{{{0, 5}, {10, 5}}}));
}

TEST(ClipToBox, LineThatComesBackStartsANewPiece) {
    EXPECT_EQ(clipped({{5, 5}, {15, 5}, {15, 8}, {5, 8}, {5, 9}}),
              (std::vector<Points>{{{5, 5}, {10, 5}}, {{10, 8}, {5, 8}, {5, 9}}}));
}

TEST(ClipToBox, InsideIsKeptWholeAndOutsideDropped) {
    const Points inside{{1, 1}, {9, 1}, {9, 9}, {1, 9}};
    EXPECT_EQ(clipped(inside), std::vector<Points>{inside});
    EXPECT_EQ(clipped({{-1, -1}, {-5, 20}, {20, 20}}), std::vector<Points>{});
    EXPECT_EQ(clipped({{3, 4}}), (std::vector<Points>{{{3, 4}}}));
    EXPECT_EQ(clipped({{30, 4}}), std::vector<Points>{});
}

TEST(MergeClose, PointsCloserThanTheDistanceToTheLastKeptAreDropped) {
    std::vector<std::size_t> sources;
    const std::vector<PathVertex> v =
        merged({{0, 0}, {0.25f, 0}, {1, 0}, {1.25f, 0}, {2, 0}}, 1, &sources);
    EXPECT_EQ(positions(v), (Points{{0, 0}, {1, 0}, {2, 0}}));
    ASSERT_EQ(v.size(), 3u);
    EXPECT_EQ(v[0].arc, 0.0f);
    EXPECT_EQ(v[1].arc, 1.0f);
    EXPECT_EQ(v[2].arc, 2.0f);
    EXPECT_EQ(sources, (std::vector<std::size_t>{0, 2, 4}));
}

TEST(MergeClose, CloseLastPointReplacesTheOneBeforeItSoTheLineEndsThere) {
    const std::vector<PathVertex> v = merged({{0, 0}, {1, 0}, {1.25f, 0}});
    EXPECT_EQ(positions(v), (Points{{0, 0}, {1.25f, 0}}));
    EXPECT_EQ(v.back().arc, 1.25f);
}

TEST(MergeClose, FirstPointIsNeverReplaced) {
    const std::vector<PathVertex> v = merged({{0, 0}, {0.125f, 0}, {0.25f, 0}});
    EXPECT_EQ(positions(v), (Points{{0, 0}, {0.25f, 0}}));
    EXPECT_EQ(v.back().arc, 0.25f);
    EXPECT_EQ(positions(merged({{7, 7}})), (Points{{7, 7}}));
}

TEST(MergeClose, ScalesToOutputPixelsBeforeMeasuring) {
    // 0.25 logical px apart: merged at scale 1, kept at scale 4 (1 output px).
    EXPECT_EQ(positions(merged({{0, 0}, {0.25f, 0}, {1, 0}}, 1)), (Points{{0, 0}, {1, 0}}));
    const std::vector<PathVertex> v = merged({{0, 0}, {0.25f, 0}, {1, 0}}, 4);
    EXPECT_EQ(positions(v), (Points{{0, 0}, {1, 0}, {4, 0}}));
    EXPECT_EQ(v.back().arc, 4.0f);
}

TEST(MergeClose, AppendsAfterWhatIsThere) {
    std::vector<PathVertex> out{{{9, 9}, 0, 5}};
    merge_close(Points{{0, 0}, {0.25f, 0}}, 1, 0.5f, out,
                [](std::size_t, glm::vec2 pos, float arc) {
                    return PathVertex{pos, 0, arc};
                });
    EXPECT_EQ(positions(out), (Points{{9, 9}, {0, 0}, {0.25f, 0}}));
}

TEST(Simplify, CollinearPointsMergeIntoOneChord) {
    std::vector<PathVertex> v = run({{0, 0}, {1, 0}, {2, 0}, {3, 0}});
    const std::size_t kept = simplify(std::span(v), 0.25f, true);
    EXPECT_EQ(positions(std::span(v).first(kept)), (Points{{0, 0}, {3, 0}}));
}

TEST(Simplify, PointWithinToleranceOfTheChordIsDroppedOneBeyondItKept) {
    std::vector<PathVertex> near = run({{0, 0}, {1, 0.2f}, {2, 0}});  // 0.2 px off the chord
    EXPECT_EQ(simplify(std::span(near), 0.25f, true), 2u);
    std::vector<PathVertex> far = run({{0, 0}, {1, 0.5f}, {2, 0}});  // 0.5 px off it
    EXPECT_EQ(simplify(std::span(far), 0.25f, true), 3u);
    EXPECT_EQ(positions(far), (Points{{0, 0}, {1, 0.5f}, {2, 0}}));
}

TEST(Simplify, LineThatTurnsBackOnTheChordIsKept) {
    std::vector<PathVertex> v = run({{0, 0}, {2, 0}, {1, 0}});
    EXPECT_EQ(simplify(std::span(v), 0.25f, true), 3u);
}

TEST(Simplify, ColoursMustFollowTheChordWithinOneLevel) {
    std::vector<PathVertex> ramp =
        run({{0, 0}, {1, 0}, {2, 0}}, {0xff000000u, 0xff000064u, 0xff0000c8u});
    EXPECT_EQ(simplify(std::span(ramp), 0.25f, false), 2u);  // 0, 100, 200: on the ramp
    std::vector<PathVertex> bump =
        run({{0, 0}, {1, 0}, {2, 0}}, {0xff000000u, 0xff00006eu, 0xff0000c8u});
    EXPECT_EQ(simplify(std::span(bump), 0.25f, false), 3u);  // 110 is 10 levels off
    EXPECT_EQ(simplify(std::span(bump), 0.25f, true), 2u);   // unless told it is one colour
}

TEST(Simplify, ChordReplacesAtMostSixteenSegments) {
    Points line;
    for (int k = 0; k < 20; ++k) line.push_back({static_cast<float>(k), 0});
    std::vector<PathVertex> v = run(line);
    const std::size_t kept = simplify(std::span(v), 0.25f, true);
    EXPECT_EQ(positions(std::span(v).first(kept)), (Points{{0, 0}, {16, 0}, {19, 0}}));
}

TEST(PathStages, ChainSplitsMergesAndSimplifies) {
    const Points points{{0, 0}, {1, 0}, {2, 0}, {nan, nan}, {5, 5}, {5, 5.25f}, {5, 7}};
    std::vector<Points> lines;
    for_each_finite_run(points, [&](std::size_t b, std::size_t e) {
        std::vector<PathVertex> v;
        merge_close(std::span(points).subspan(b, e - b), 1, 0.5f, v,
                    [](std::size_t, glm::vec2 pos, float arc) {
                        return PathVertex{pos, 0, arc};
                    });
        v.resize(simplify(std::span(v), 0.25f, true));
        lines.push_back(positions(v));
    });
    EXPECT_EQ(lines, (std::vector<Points>{{{0, 0}, {2, 0}}, {{5, 5}, {5, 7}}}));
}

}  // namespace
}  // namespace phasespace::render
