#include "core/scene_loader.h"

#include <gtest/gtest.h>

#include "tests/core/scene_test_support.h"

namespace lmm {
namespace {

using namespace lmm::test;

const char* kPaperScene = R"({
  "format": 1,
  "name": "spheres",
  "camera": {"eye": [0, 6, -12], "look_at": [0, 1, 0], "up": [0, 1, 0],
             "fov": 40, "resolution": [800, 600]},
  "lights": [{"position": [0, 10, 4], "intensity": 120, "falloff": "inverse_square"},
             {"position": [1, 2, 3], "intensity": [1, 2, 3], "falloff": "none"}],
  "materials": {
    "white": {"colour": [1, 1, 1], "kd": 0.8},
    "glass": {"colour": [1, 0.5, 1], "kd": 0.1, "ks": 0.4, "exponent": 80, "kr": 0.1,
              "kt": 0.6, "eta": 1.5}
  },
  "shapes": [
    {"type": "box", "min": [-6, -0.5, -6], "max": [6, 0, 6], "material": "white"},
    {"type": "sphere", "centre": [2, 2, 0], "radius": 2, "material": "glass"},
    {"type": "sphere", "centre": [-2, 1, 0], "radius": 1, "material": "white"},
    {"type": "quad", "corner": [0, 0, 0], "edge1": [1, 0, 0], "edge2": [0, 0, 1],
     "material": "white"}
  ],
  "render": {"max_depth": 7, "min_weight": 0.01, "spp": 4,
             "background": [0.1, 0.2, 0.3], "ambient": [0.05, 0.05, 0.05]},
  "integrator": {"light_mesh": {"step": 0.05, "radius_factor": 2}}
})";

TEST(SceneLoader, PaperSceneFieldsParseToTheRightNumbers) {
  const Scene s = parse(kPaperScene);
  EXPECT_EQ(s.name, "spheres");
  EXPECT_EQ(s.source_path, "test.json");
  EXPECT_EQ(s.camera.eye, Vec3(0, 6, -12));
  EXPECT_EQ(s.camera.look_at, Vec3(0, 1, 0));
  EXPECT_EQ(s.camera.vertical_fov_degrees, 40.0);
  EXPECT_EQ(s.camera.width, 800);
  EXPECT_EQ(s.camera.height, 600);
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.lights[0].position, Vec3(0, 10, 4));
  EXPECT_EQ(s.lights[0].intensity, Rgb(120.0));
  EXPECT_EQ(s.lights[0].falloff, Falloff::InverseSquare);
  EXPECT_EQ(s.lights[1].intensity, Rgb(1, 2, 3));
  EXPECT_EQ(s.lights[1].falloff, Falloff::None);
  ASSERT_EQ(s.materials.size(), 2u);
  const Material& glass = s.materials[1];
  EXPECT_EQ(glass.name, "glass");
  EXPECT_EQ(glass.colour, Rgb(1, 0.5, 1));
  EXPECT_EQ(glass.kd, 0.1);
  EXPECT_EQ(glass.ks, 0.4);
  EXPECT_EQ(glass.exponent, 80.0);
  EXPECT_EQ(glass.kr, 0.1);
  EXPECT_EQ(glass.kt, 0.6);
  EXPECT_EQ(glass.eta, 1.5);
  EXPECT_EQ(s.materials[0].kd, 0.8);
  EXPECT_EQ(s.materials[0].ks, 0.0);
  ASSERT_EQ(s.spheres.size(), 2u);
  EXPECT_EQ(s.spheres[0].centre, Vec3(2, 2, 0));
  EXPECT_EQ(s.spheres[0].radius, 2.0);
  EXPECT_EQ(s.spheres[0].material, 1u);
  EXPECT_EQ(s.spheres[1].material, 0u);
  EXPECT_EQ(s.spheres[0].where.line, 15);
  EXPECT_EQ(s.spheres[0].where.column, 5);
  ASSERT_EQ(s.meshes.size(), 2u);
  EXPECT_EQ(s.meshes[0].triangle_count(), 12u);
  EXPECT_EQ(s.meshes[0].vertex_count(), 8u);
  EXPECT_EQ(s.meshes[0].positions().size(), 8u * 3);
  EXPECT_FALSE(s.meshes[0].has_normals());
  EXPECT_EQ(s.meshes[1].triangle_count(), 2u);
  EXPECT_EQ(s.render.max_depth, 7);
  EXPECT_EQ(s.render.min_weight, 0.01);
  EXPECT_EQ(s.render.samples_per_pixel, 4);
  EXPECT_EQ(s.render.background, Rgb(0.1, 0.2, 0.3));
  EXPECT_EQ(s.render.ambient, Rgb(0.05));
  EXPECT_EQ(s.integrator.light_mesh.step, 0.05);
  EXPECT_EQ(s.integrator.light_mesh.radius_factor, 2.0);
  EXPECT_EQ(s.bounds().lo, Vec3(-6, -0.5, -6));
  EXPECT_EQ(s.bounds().hi, Vec3(6, 4, 6));
}

TEST(SceneLoader, DefaultsFollowTheFormat) {
  const Scene s = parse_scene(scene_with(R"("comment": "nothing else")"), "dir/my_scene.json", ".");
  EXPECT_EQ(s.name, "my_scene");
  const Camera defaults;
  EXPECT_EQ(s.camera.up, defaults.up);
  EXPECT_EQ(s.camera.vertical_fov_degrees, 40.0);
  EXPECT_EQ(s.camera.width, 800);
  EXPECT_EQ(s.camera.height, 600);
  EXPECT_TRUE(s.lights.empty());
  EXPECT_EQ(s.render.max_depth, 5);
  EXPECT_EQ(s.render.samples_per_pixel, 1);
  EXPECT_EQ(s.integrator.light_mesh.step, 0.15);
  EXPECT_EQ(s.integrator.light_mesh.radius_factor, 1.5);
  const Scene lit = parse(scene_with(R"("lights": [{"position": [1, 2, 3]}])"));
  EXPECT_EQ(lit.lights[0].intensity, Rgb(1.0));
  EXPECT_EQ(lit.lights[0].falloff, Falloff::InverseSquare);
}

TEST(SceneLoader, CommentsAndShapeNamesAreAccepted) {
  const Scene s = parse(
      scene_with(R"("materials": {"comment": "a note", "white": {"comment": "matte", "kd": 0.5}},
    "lights": [{"comment": "key", "position": [0, 1, 0]}],
    "shapes": [{"comment": "floor", "type": "box", "name": "floor", "min": [0, 0, 0], "max": [1, 1, 1], "material": "white",
                "transform": [{"comment": "up", "translate": [0, 1, 0]}]}],
    "render": {"comment": "fast"}, "integrator": {"light_mesh": {"comment": "coarse"}})"));
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].kd, 0.5);
  EXPECT_EQ(s.meshes[0].name, "floor");
  EXPECT_EQ(s.meshes[0].vertex(0), Vec3(0, 1, 0));
  expect_error(scene_with(R"("render": {"comment": 3})"),
               "expected a string for 'comment', found number 3", "3}");
}

TEST(SceneLoader, FormatVersionIsChecked) {
  expect_error(R"({"camera": {}})", "missing key 'format' in the scene", "{");
  expect_error(R"({"format": 2})", "unsupported scene format 2 (this lmm reads format 1)", "2");
  expect_error(R"({"format": "1"})", "expected an integer for 'format', found string \"1\"",
               "\"1\"");
  expect_error("[1]", "expected an object for the scene, found array [1]", "[");
}

TEST(SceneLoader, UnknownKeysSuggestTheClosestKnownKey) {
  expect_error(
      scene_with(kWhite +
                 "\n\"shapes\": [{\"type\": \"sphere\", \"centre\": [0, 0, 0], \"radious\": 1}]"),
      "unknown key 'radious' in sphere (did you mean 'radius'?)", "\"radious\"");
  expect_error(scene_with(R"("shape": [])"),
               "unknown key 'shape' in the scene (did you mean 'shapes'?)", "\"shape\"");
  expect_error(scene_with(R"("materials": {"m": {"color": [1, 1, 1]}})"),
               "unknown key 'color' in material \"m\" (did you mean 'colour'?)", "\"color\"");
  expect_error(scene_with(R"("render": {"sp": 4})"),
               "unknown key 'sp' in render (did you mean 'spp'?)", "\"sp\"");
}

TEST(SceneLoader, MaterialErrors) {
  const auto material = [](const std::string& body) {
    return scene_with(R"("materials": {"m": {)" + body + "}}");
  };
  expect_error(material(R"("kd": -0.5)"), "'kd' must be in [0, 1000], found -0.5", "-0.5");
  expect_error(material(R"("ks": -1)"), "'ks' must be in [0, 1000], found -1", "-1");
  expect_error(material(R"("kr": -1)"), "'kr' must be in [0, 1], found -1", "-1");
  expect_error(material(R"("kt": -0.1)"), "'kt' must be in [0, 1], found -0.1", "-0.1");
  expect_error(material(R"("kt": 1.5)"), "'kt' must be in [0, 1], found 1.5", "1.5");
  expect_error(material(R"("eta": 0)"), "'eta' must be in [0.001, 1000], found 0", "0}");
  expect_error(material(R"("eta": 1e34)"), "'eta' must be in [0.001, 1000], found 1e34", "1e34");
  expect_error(material(R"("exponent": -3)"), "'exponent' must be > 0, found -3", "-3");
  expect_error(material(R"("colour": [1, -0.5, 1])"), "'colour[1]' must be in [0, 1000], found -0.5",
               "-0.5");
  expect_error(material(R"("kd": "high")"), "expected a number for 'kd', found string \"high\"",
               "\"high\"");
  expect_error(scene_with(R"("materials": {"": {}})"), "a material name must not be empty", "\"\"");
  expect_error(scene_with(R"("materials": [])"),
               "expected an object (name -> material) for 'materials'", "[]");
}

// Finite values whose products overflow float: intensity 1e300 times a colour of 1e10 rendered
// NaN pixels. Every scalar that multiplies into radiance is bounded where the scene says it.
TEST(SceneLoader, RadianceFactorsBeyondTheirBoundsAreLocatedErrors) {
  const auto material = [](const std::string& body) {
    return scene_with(R"("materials": {"m": {)" + body + "}}");
  };
  const auto light = [](const std::string& intensity) {
    return scene_with(R"("lights": [{"position": [0, 1, 0], "intensity": )" + intensity + "}]");
  };
  expect_error(light("1e300"), "'intensity' must be in [0, 1e+15], found 1e300", "1e300");
  expect_error(light("[1, 2e15, 1]"), "'intensity[1]' must be in [0, 1e+15], found 2e15", "2e15");
  expect_error(material(R"("colour": [1, 1, 1e10])"),
               "'colour[2]' must be in [0, 1000], found 1e10", "1e10");
  expect_error(material(R"("kd": 1e300)"), "'kd' must be in [0, 1000], found 1e300", "1e300");
  expect_error(material(R"("ks": 1001)"), "'ks' must be in [0, 1000], found 1001", "1001");
  expect_error(material(R"("kr": 1.5)"), "'kr' must be in [0, 1], found 1.5", "1.5");
  expect_error(scene_with(R"("render": {"ambient": [1e16, 0, 0]})"),
               "'ambient[0]' must be in [0, 1e+15], found 1e16", "1e16");
  expect_error(scene_with(R"("render": {"background": [0, 1e300, 0]})"),
               "'background[1]' must be in [0, 1e+15], found 1e300", "1e300");
  // The bounds themselves are accepted.
  const Scene at_bounds = parse(scene_with(
      R"("lights": [{"position": [0, 1, 0], "intensity": 1e15}],
         "materials": {"m": {"colour": [1000, 1000, 1000], "kd": 1000, "ks": 1000, "kr": 1}},
         "render": {"ambient": [1e15, 1e15, 1e15], "background": [1e15, 0, 0]})"));
  EXPECT_EQ(at_bounds.lights.at(0).intensity.r, 1e15);
  EXPECT_EQ(at_bounds.materials.at(0).kr, 1.0);
}

TEST(SceneLoader, CameraErrors) {
  const auto camera = [](const std::string& body) {
    return "{\"format\": 1,\n\"camera\": {" + body + "}}";
  };
  const std::string base = R"("eye": [0, 0, -5], "look_at": [0, 0, 0], )";
  expect_error(camera(base + R"("resolution": [0, 600])"),
               "the width in 'resolution' must be in [1, 65536], found [0, 600]", "0, 600");
  expect_error(camera(base + R"("resolution": [800, -1])"),
               "the height in 'resolution' must be in [1, 65536], found [800, -1]", "-1");
  expect_error(camera(base + R"("resolution": [65537, 48])"),
               "the width in 'resolution' must be in [1, 65536], found [65537, 48]", "65537");
  // --res passes its digits on as written; a count beyond int is not wrapped to a small one.
  SceneLoadOptions wide;
  wide.overrides = {"camera.resolution=[4294967360,48]"};
  EXPECT_THROW(parse(camera(base + R"("fov": 40)"), ".", wide), SceneError);
  expect_error(camera(base + R"("resolution": [800.5, 600])"),
               "expected an integer for 'resolution[0]', found number 800.5", "800.5");
  expect_error(camera(base + R"("resolution": [800])"),
               "expected [width, height] for 'resolution', found array [800]", "[800]");
  expect_error(camera(base + R"("fov": 180)"), "'fov' must be in (0, 180) degrees, found 180",
               "180");
  expect_error(camera(base + R"("fov": 0)"), "'fov' must be in (0, 180) degrees, found 0", "0}");
  expect_error(camera(base + R"("up": [0, 0, 2])"),
               "'up' [0, 0, 2] is parallel to the view direction", "[0, 0, 2]");
  expect_error(camera(R"("eye": [0, 5, 0], "look_at": [0, 0, 0])"),
               "the default 'up' [0, 1, 0] is parallel to the view direction", "{\"eye\"");
  expect_error(camera(R"("eye": [1, 2, 3], "look_at": [1, 2, 3])"),
               "'look_at' equals 'eye' [1, 2, 3]: the view direction is undefined", "[1, 2, 3]}");
  expect_error(camera(R"("eye": [0, 0, -5])"), "missing key 'look_at' in camera", "{\"eye\"");
  expect_error("{\"format\": 1}", "missing key 'camera' in the scene", "{");
}

TEST(SceneLoader, LightRenderAndLightMeshErrors) {
  expect_error(scene_with(R"("lights": [{"position": [0, 1, 0], "intensity": -2}])"),
               "'intensity' must be in [0, 1e+15], found -2", "-2");
  expect_error(scene_with(R"("lights": [{"position": [0, 1, 0], "intensity": [1, -2, 1]}])"),
               "'intensity[1]' must be in [0, 1e+15], found -2", "-2");
  expect_error(scene_with(R"("lights": [{"position": [0, 1, 0], "intensity": "bright"}])"),
               "expected a number or [r, g, b] for 'intensity', found string \"bright\"",
               "\"bright\"");
  expect_error(scene_with(R"("lights": [{"position": [0, 1, 0], "falloff": "inverse_sqare"}])"),
               "unknown falloff 'inverse_sqare' (expected 'inverse_square' or 'none')",
               "\"inverse_sqare\"");
  expect_error(scene_with(R"("lights": [{"intensity": 1}])"), "missing key 'position' in light",
               "{\"intensity\"");
  expect_error(scene_with(R"("lights": {"position": [0, 1, 0]})"),
               "expected an array for 'lights', found object", "{\"position\"");
  expect_error(scene_with(R"("render": {"spp": 0})"), "'spp' must be >= 1, found 0", "0}");
  expect_error(scene_with(R"("render": {"max_depth": 0})"), "'max_depth' must be >= 1, found 0",
               "0}");
  expect_error(scene_with(R"("render": {"min_weight": 1})"),
               "'min_weight' must be in [0, 1), found 1", "1}");
  expect_error(scene_with(R"("render": {"background": [0, 0, -1]})"),
               "'background[2]' must be in [0, 1e+15], found -1", "-1");
  expect_error(scene_with(R"("integrator": {"light_mesh": {"step": 0}})"),
               "'step' must be > 0, found 0", "0}");
  expect_error(scene_with(R"("integrator": {"light_mesh": {"step": -0.1}})"),
               "'step' must be > 0, found -0.1", "-0.1");
  expect_error(scene_with(R"("integrator": {"light_mesh": {"radius_factor": 0.8}})"),
               "'radius_factor' must be >= sqrt(3)/2 = 0.866 (a sphere of radius kl*h can then "
               "contain no lattice point), found 0.8",
               "0.8");
  // The candidate work per shaded point grows as kl^3: 101 or 1e6 never finished.
  expect_error(scene_with(R"("integrator": {"light_mesh": {"radius_factor": 101}})"),
               "'radius_factor' must be <= 8 (Psi's work per shaded point grows as kl^3", "101");
  EXPECT_EQ(parse(scene_with(R"("integrator": {"light_mesh": {"radius_factor": 8}})"))
                .integrator.light_mesh.radius_factor,
            kMaxRadiusFactor);
  EXPECT_EQ(
      parse(scene_with(R"("integrator": {"light_mesh": {"radius_factor": 0.8660254037844386}})"))
          .integrator.light_mesh.radius_factor,
      kMinRadiusFactor);
}

// The "integrator" block describes the whole render; every value is read, and a flag is an
// override of the same value (apps/render_command.cpp), so both meet the same checks.
// Finite but huge values reached Embree, whose float ray-validity assertion aborted the process:
// the loader refuses them where they are written.
TEST(SceneLoader, PositionsBeyondTheTracersRangeAreLocatedErrors) {
  expect_error(R"({"format": 1, "camera": {"eye": [0, 0, -2e18], "look_at": [0, 0, 0]}})",
               "'eye' [0, 0, -2e18] is beyond the tracer's range (|x| <= 1e15)", "[0, 0, -2e18]");
  expect_error(scene_with(R"("lights": [{"position": [1e16, 0, 0]}])"),
               "'position' [1e16, 0, 0] is beyond the tracer's range", "[1e16");
  expect_error(scene_with(kWhite + std::string(R"(
"shapes": [{"type": "sphere", "centre": [0, 1e19, 0], "radius": 1, "material": "white"}])")),
               "the sphere reaches beyond the tracer's range", "[0, 1e19");
  expect_error(scene_with(kWhite + std::string(R"(
"shapes": [{"type": "sphere", "centre": [0, 0, 0], "radius": 1e39, "material": "white"}])")),
               "the sphere reaches beyond the tracer's range", "[0, 0, 0], \"radius\": 1e39");
  expect_error(scene_with(kWhite + std::string(R"(
"shapes": [{"type": "box", "min": [0, 0, 0], "max": [1, 1, 1], "material": "white",
            "transform": [{"translate": [3e15, 0, 0]}]}])")),
               "the box has a vertex beyond the tracer's range", "{\"type\": \"box\"");
  // The largest scene that fits still loads.
  EXPECT_NO_THROW(parse(R"({"format": 1, "camera": {"eye": [0, 0, -1e15], "look_at": [0, 0, 0]}})"));
}

TEST(SceneLoader, IntegratorBlockDescribesTheRender) {
  const Scene plain = parse(scene_with(R"("name": "plain")"));
  EXPECT_EQ(plain.integrator.method, RenderMethod::Rrta);
  EXPECT_EQ(plain.integrator.shadows, ShadowMode::Straight);
  EXPECT_TRUE(plain.integrator.light_mesh.cache.empty());
  const Scene s = parse(scene_with(R"("integrator": {"method": "lmm", "shadows": "refracted",
      "caustic_weight": "physical",
      "light_paths": {"max_crossings": 2, "path_grid": 64, "exact_spheres": false,
                      "max_seeds": 12},
      "light_mesh": {"step": 0.1, "radius_factor": 2, "cache": "cache/mesh.lmc",
                     "lattice_points": "view", "directions": "straight"}})"),
                        "/scenes");
  const IntegratorSettings& i = s.integrator;
  EXPECT_EQ(i.method, RenderMethod::Lmm);
  EXPECT_EQ(i.shadows, ShadowMode::Refracted);
  EXPECT_EQ(i.caustic_weight, CausticWeight::Physical);
  EXPECT_EQ(i.paths.max_crossings, 2);
  EXPECT_EQ(i.paths.path_grid, 64);
  EXPECT_FALSE(i.paths.exact_spheres);
  EXPECT_EQ(i.paths.max_seeds, 12);
  EXPECT_EQ(i.light_mesh.step, 0.1);
  EXPECT_EQ(i.light_mesh.radius_factor, 2.0);
  EXPECT_EQ(i.light_mesh.cache, "/scenes/cache/mesh.lmc");  // relative to the scene file
  EXPECT_EQ(i.light_mesh.lattice_points, LatticePoints::View);
  EXPECT_EQ(i.light_mesh.directions, LmmDirections::Straight);

  SceneLoadOptions flags;
  flags.overrides = {"integrator.method=\"rrta\"", "integrator.light_mesh.step=0.3"};
  const Scene overridden = parse(scene_with(R"("integrator": {"method": "lmm",
      "light_mesh": {"step": 0.1}})"),
                                 ".", flags);
  EXPECT_EQ(overridden.integrator.method, RenderMethod::Rrta);
  EXPECT_EQ(overridden.integrator.light_mesh.step, 0.3);
}

TEST(SceneLoader, AMaterialsCommentMustBeAString) {
  expect_error(scene_with(R"("materials": {"comment": {"kd": 0.5}})"),
               "expected a string for 'comment', found object", "{\"kd\"");
}

TEST(SceneLoader, IntegratorBlockErrorsAreLocated) {
  expect_error(scene_with(R"("integrator": {"metod": "lmm"})"),
               "unknown key 'metod' in integrator (did you mean 'method'?)", "\"metod\"");
  expect_error(scene_with(R"("integrator": {"method": "photons"})"),
               "unknown method 'photons' (expected 'rrta' or 'lmm')", "\"photons\"");
  expect_error(scene_with(R"("integrator": {"shadows": "bent"})"),
               "unknown shadow mode 'bent' (expected 'straight' or 'refracted')", "\"bent\"");
  expect_error(scene_with(R"("integrator": {"caustic_weight": 1})"),
               "expected a string for 'caustic_weight', found number 1", "1}");
  expect_error(scene_with(R"("integrator": {"light_mesh": {"lattice_points": "some"}})"),
               "unknown lattice points 'some' (expected 'auto', 'view' or 'all')", "\"some\"");
  expect_error(scene_with(R"("integrator": {"light_paths": {"max_crossings": 0}})"),
               "'max_crossings' must be in [1, 64], found 0", "0}");
  expect_error(scene_with(R"("integrator": {"light_paths": {"path_grid": 5000}})"),
               "'path_grid' must be in [2, 4096], found 5000", "5000}");
  expect_error(scene_with(R"("integrator": {"light_paths": {"max_seeds": -1}})"),
               "'max_seeds' must be in [0, 1000000], found -1", "-1}");
  expect_error(scene_with(R"("integrator": {"light_mesh": {"cache": ""}})"),
               "'cache' must name a file", "\"\"");
  // The block's old place, at the top level, says where it went.
  expect_error(scene_with(R"("light_mesh": {"step": 0.1})"),
               "'light_mesh' belongs in the \"integrator\" block", "{\"step\"");
}

// One table per enum turns names into values and back.
TEST(EnumNames, NamesRoundTripAndUnknownNamesListTheKnownOnes) {
  for (const auto& e : kLatticePointsNames.entries())
    EXPECT_EQ(kLatticePointsNames.parse(e.name), e.value);
  EXPECT_EQ(to_string(ShadowMode::Refracted), "refracted");
  EXPECT_EQ(kFalloffNames.find("none"), Falloff::None);
  EXPECT_FALSE(kFalloffNames.find("None").has_value());
  try {
    kCausticWeightNames.parse("bright");
    ADD_FAILURE() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "unknown caustic weight 'bright' (expected 'paper' or 'physical')");
  }
}

TEST(SceneLoader, OverridesApplyBeforeInterpretation) {
  SceneLoadOptions options;
  options.overrides = {"camera.fov=30", "lights.0.intensity=[50,60,70]", "render.spp=16",
                       "camera.resolution=[64,48]", "name=renamed"};
  const Scene s = parse(kPaperScene, ".", options);
  EXPECT_EQ(s.camera.vertical_fov_degrees, 30.0);
  EXPECT_EQ(s.lights[0].intensity, Rgb(50, 60, 70));
  EXPECT_EQ(s.render.samples_per_pixel, 16);
  EXPECT_EQ(s.camera.width, 64);
  EXPECT_EQ(s.camera.height, 48);
  EXPECT_EQ(s.name, "renamed");
}

TEST(SceneLoader, OverrideErrorsNameTheOverride) {
  SceneLoadOptions options;
  options.overrides = {"lights.5.intensity=3"};
  try {
    parse(kPaperScene, ".", options);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where().to_string(), "<-D lights.5.intensity=3>:1:8");
    EXPECT_EQ(e.message(), "index 5 is out of range: 'lights' has 2 elements");
  }
  options.overrides = {"camera.fov=abc"};
  try {
    parse(kPaperScene, ".", options);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where().to_string(), "<-D camera.fov=abc>:1:12");
    EXPECT_EQ(e.message(), "expected a number for 'fov', found string \"abc\"");
  }
  options.overrides = {"camera.fvo=20"};
  try {
    parse(kPaperScene, ".", options);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where().to_string(), "<-D camera.fvo=20>:1:8");
    EXPECT_EQ(e.message(), "unknown key 'fvo' in camera (did you mean 'fov'?)");
  }
  options.overrides = {"camera"};
  EXPECT_THROW(parse(kPaperScene, ".", options), UsageError);
}

TEST(SceneLoader, LoadSceneReadsFilesAndReportsMissingOnes) {
  TempDir tmp;
  tmp.write("quad.ply", small_ply());
  const std::string path = tmp.write(
      "room.json",
      scene_with(kWhite +
                 R"("shapes": [{"type": "mesh", "file": "quad.ply", "material": "white"}])"));
  const Scene s = load_scene(path);
  EXPECT_EQ(s.name, "room");
  EXPECT_EQ(s.source_path, path);
  EXPECT_EQ(s.triangle_count(), 2u);
  EXPECT_THROW(load_scene(tmp.dir() + "/nope.json"), IoError);
  try {
    load_scene(tmp.write("broken.json", "{\n\"format\": 1,,\n}"));
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where().to_string(), tmp.dir() + "/broken.json:2:13");
  }
}

}  // namespace
}  // namespace lmm
