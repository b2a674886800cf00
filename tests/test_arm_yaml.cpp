// closed_loop/arm_yaml: the arm's YAML, each joint merged over the default joint, and its
// rejections naming the dotted key.
#include <gtest/gtest.h>

#include <string>

#include "closed_loop/arm_yaml.hpp"
#include "common/input_error.hpp"

namespace {

using jtf::closed_loop::parse_arm_config;
using jtf::sim::ArmConfig;
using jtf::sim::ArmJointConfig;

std::string error_of(const std::string& yaml) {
  try {
    parse_arm_config(yaml, ArmConfig{});
  } catch (const jtf::InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(ArmYaml, EachJointIsMergedOverTheDefaultJoint) {
  const ArmConfig c = parse_arm_config(
      "arm: {joints: [{twist_rad: 1.57}, {}, {twist_rad: 0.5, gear_ratio: 50}], payload_kg: 2}",
      ArmConfig{});
  ASSERT_EQ(c.joints.size(), 3u);
  const ArmJointConfig d;
  EXPECT_EQ(c.joints[0].twist_rad, 1.57);
  EXPECT_EQ(c.joints[0].gear_ratio, d.gear_ratio);
  EXPECT_EQ(c.joints[1].twist_rad, d.twist_rad);
  EXPECT_EQ(c.joints[2].twist_rad, 0.5);
  EXPECT_EQ(c.joints[2].gear_ratio, 50.0);
  EXPECT_EQ(c.joints[2].link_mass_kg, d.link_mass_kg);
  EXPECT_EQ(c.payload_kg, 2.0);
}

TEST(ArmYaml, AListOfNEntriesMakesAnNJointArm) {
  EXPECT_EQ(parse_arm_config("arm: {joints: [{}, {}, {}, {}, {}, {}, {}]}", {}).joints.size(), 7u);
  EXPECT_EQ(parse_arm_config("arm: {joints: [{}]}", {}).joints.size(), 1u);
  EXPECT_EQ(parse_arm_config("", {}).joints.size(), 3u);  // an empty file: the default arm
  EXPECT_EQ(parse_arm_config("arm: {payload_kg: 1}", {}).joints.size(), 3u);
}

TEST(ArmYaml, BadInputNamesTheDottedKey) {
  EXPECT_EQ(error_of("arm: {joints: [{}, {gear_ratio: 0}]}"),
            "arm.joints[1].gear_ratio: must be finite and > 0");
  EXPECT_EQ(error_of("arm: {joints: [{}, {gear_ratio: .nan}]}"),
            "arm.joints[1].gear_ratio: must be finite (NaN and Inf are rejected)");
  EXPECT_EQ(error_of("arm: {joints: [{twist: 1}]}"), "arm.joints[0].twist: unknown key");
  EXPECT_EQ(error_of("arm: {joints: [{}, {}, {}, {}, {}, {}, {}, {}]}"),
            "arm.joints: must be a list of 1 to 7 joints");
  EXPECT_EQ(error_of("arm: {joints: []}"), "arm.joints: must be a list of 1 to 7 joints");
  EXPECT_EQ(error_of("arm: {payload_kg: -1}"), "arm.payload_kg: must be finite and >= 0");
  EXPECT_EQ(error_of("arm: {joints: [{sensor_gain: -0.03}]}"),
            "arm.joints[0].sensor_gain: must be finite and > 0");
  EXPECT_EQ(error_of("arm: {joints: [{rotor_inertia_kgm2: fast}]}"),
            "arm.joints[0].rotor_inertia_kgm2: must be a number, got 'fast'");
  EXPECT_EQ(error_of("arms: {}"), "arms: unknown key");
  EXPECT_EQ(error_of("arm: {max_step_s: 1e-12}"), "arm.max_step_s: must be within [1e-6, 1e-2] s");
}

}  // namespace
