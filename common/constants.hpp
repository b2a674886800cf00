// Mathematical constants, named once for every layer (firmware/, sim/, tools/, tests): no M_PI,
// no local kPi. Includes nothing else of the project.
#pragma once
#include <numbers>

namespace jtf {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline constexpr float kPiF = std::numbers::pi_v<float>;
inline constexpr float kTwoPiF = 2.0f * std::numbers::pi_v<float>;

}  // namespace jtf
