// [model] force, params and drive: parsed, validated with their place, built into ensembles,
// written back.

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "scene/scene.h"
#include "sim/force.h"

namespace phasespace::scene {
namespace {

std::string error_of(const std::string& text) {
    try {
        (void)parse_scene(text, "s.toml");
    } catch (const InvalidInput& e) {
        return e.what();
    }
    return "(parsed)";
}

TEST(SceneForce, AnExpressionWithSweptParametersBuildsEveryCombination) {
    const Scene s = parse_scene(
        "[model]\nforce = \"-k*q - c*v - beta*q^3 + F0*cos(Omega*t)\"\nk = -1\nc = 0.2\n"
        "params = { beta = [0.5, 1, 2], F0 = 0.3, Omega = { lin = [1, 2, 2] } }\n"
        "[initial]\nkind = \"line\"\nn = 2\nfrom = [1, 0]\nto = [2, 0]\n",
        "s.toml");
    const sim::Ensemble e = make_ensemble(s);
    ASSERT_EQ(e.size(), 2u * 3u * 2u);
    ASSERT_TRUE(e.general_force());
    EXPECT_EQ(e.force->preset(), sim::ForcePreset::expression);
    ASSERT_EQ(e.p.size(), 3u);
    // sorted by name (F0, Omega, beta), the last fastest
    EXPECT_EQ(e.force->params()[2].name, "beta");
    EXPECT_EQ(e.p[0][0], 0.3);
    EXPECT_EQ(e.p[2][0], 0.5);
    EXPECT_EQ(e.p[2][1], 1);
    EXPECT_EQ(e.p[2][2], 2);
    EXPECT_EQ(e.p[1][2], 1);
    EXPECT_EQ(e.p[1][3], 2);
    EXPECT_EQ(e.k[0], -1);
    EXPECT_EQ(e.q[6], 2);
    EXPECT_EQ(parse_scene(to_toml(s), "s.toml"), s) << to_toml(s);
}

TEST(SceneForce, APresetWithADriveWritesBack) {
    const Scene s = parse_scene(
        "[model]\nforce = \"pendulum\"\nparams = { L = 2 }\ndrive = { F0 = [0, 0.5], Omega = 1.5 "
        "}\n"
        "[sim]\nnewton_iterations = 7\nnewton_tolerance = 1e-10\n",
        "s.toml");
    const sim::Ensemble e = make_ensemble(s);
    ASSERT_EQ(e.size(), 2u);
    ASSERT_EQ(e.force->params().size(), 4u);  // g, L, F0, Omega
    EXPECT_EQ(e.p[0][0], 9.81);
    EXPECT_EQ(e.p[1][0], 2);
    EXPECT_EQ(e.p[2][1], 0.5);
    EXPECT_TRUE(e.force->depends_on_t());
    EXPECT_EQ(run_params(s, 0.01).newton_iterations, 7);
    EXPECT_EQ(run_params(s, 0.01).newton_tolerance, 1e-10);
    EXPECT_EQ(parse_scene(to_toml(s), "s.toml"), s) << to_toml(s);
}

TEST(SceneForce, PortraitOverlaysAndTheWrappedAngleWriteBack) {
    const Scene s = parse_scene(
        "[model]\nforce = \"pendulum\"\nparams = { g = 9.81, L = 2 }\n[[panel]]\n"
        "overlays = [\"equilibria\", \"nullclines\", \"streamlines\", \"levels\", "
        "\"separatrices\", \"reference\"]\nwrap_angle = true\n",
        "s.toml");
    ASSERT_EQ(s.panels.size(), 1u);
    EXPECT_TRUE(s.panels[0].wrap_angle);
    EXPECT_EQ(s.panels[0].overlays.size(), 6u);
    EXPECT_EQ(parse_scene(to_toml(s), "s.toml"), s) << to_toml(s);
}

TEST(SceneForce, TheLinearModelWritesAsBefore) {
    const Scene s = parse_scene("[model]\nk = 50\n", "s.toml");
    EXPECT_EQ(to_toml(s).find("force"), std::string::npos);
    EXPECT_FALSE(make_ensemble(s).general_force());
}

TEST(SceneForce, ErrorsNameTheKeyAndTheColumnInsideTheExpression) {
    EXPECT_EQ(error_of("[model]\nforce = \"-k*q + * v\"\n"),
              "s.toml:2:9: model.force: column 8 of the expression: unexpected '*'");
    EXPECT_NE(error_of("[model]\nforce = \"-k*q - gamma*v\"\n")
                  .find("s.toml:2:9: model.force: column 8 of the expression: unknown name "
                        "'gamma' (allowed: t, q, v, m, k, c, pi)"),
              std::string::npos);
    EXPECT_NE(error_of("[model]\nforce = \"duffing\"\nparams = { gamma = 1 }\n")
                  .find("model.params.gamma: unknown parameter for force duffing (allowed: beta)"),
              std::string::npos);
    EXPECT_NE(error_of("[model]\nparams = { beta = 1 }\n").find("has no parameters"),
              std::string::npos);
    EXPECT_NE(error_of("[model]\nforce = \"duffing\"\ndrive = { F0 = 1 }\n")
                  .find("model.drive: needs both F0 [N] and Omega [1/s]"),
              std::string::npos);
    EXPECT_NE(error_of("[model]\nk = -1\n").find("model.k: must be > 0"), std::string::npos);
    EXPECT_NE(error_of("[model]\nforce = \"-1/q\"\n[initial]\nq0 = 0\n")
                  .find("the force -1/q is -inf at spring 0's initial state"),
              std::string::npos);
    EXPECT_NE(error_of("[sim]\nnewton_iterations = 0\n").find("sim.newton_iterations"),
              std::string::npos);
}

}  // namespace
}  // namespace phasespace::scene
