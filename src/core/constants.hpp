#pragma once
namespace shz {
inline constexpr double kPi = 3.14159265358979323846;
}
