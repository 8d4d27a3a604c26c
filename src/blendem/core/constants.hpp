#pragma once

namespace blendem {
inline constexpr double kPi = 3.14159265358979323846;
}
