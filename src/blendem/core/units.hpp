#pragma once
// Physical quantities given as text ("1.5 mm", "20 rpm", "2500 kg/m3") are
// converted to SI here, at the edge; nothing inside the engine sees a unit.
#include <optional>
#include <string>
#include <string_view>

namespace blendem {

// Exponents of mass, length, time and angle. Angle is kept as its own
// dimension so that "deg" cannot be given where a length is meant; SI radians
// are dimensionless otherwise, so rad/s and 1/s are accepted for each other.
struct Dimension {
  int mass = 0, length = 0, time = 0, angle = 0;
  bool operator==(const Dimension&) const = default;
};

namespace dim {
inline constexpr Dimension none{};
inline constexpr Dimension length{0, 1, 0, 0};
inline constexpr Dimension mass{1, 0, 0, 0};
inline constexpr Dimension time{0, 0, 1, 0};
inline constexpr Dimension angle{0, 0, 0, 1};
inline constexpr Dimension velocity{0, 1, -1, 0};
inline constexpr Dimension acceleration{0, 1, -2, 0};
inline constexpr Dimension angular_velocity{0, 0, -1, 1};
inline constexpr Dimension density{1, -3, 0, 0};
inline constexpr Dimension stiffness{1, 0, -2, 0};  // N/m
inline constexpr Dimension force{1, 1, -2, 0};
inline constexpr Dimension pressure{1, -1, -2, 0};  // Pa
}  // namespace dim

std::string to_string(Dimension d);

struct Quantity {
  double value_si = 0;
  Dimension dimension;
};

// Parses "<number> <unit expression>", e.g. "1.5 mm", "9.81 m/s2", "1e-5 s".
// Returns nullopt and sets `error` when the text is not a quantity.
std::optional<Quantity> parse_quantity(std::string_view text, std::string& error);

// True when a value of dimension `given` may be used where `wanted` is asked:
// equal dimensions, or equal up to the angle exponent where `wanted` is an
// angular velocity or a plain angle given in radians-free SI (1/s).
bool dimension_accepts(Dimension wanted, Dimension given);

}  // namespace blendem
