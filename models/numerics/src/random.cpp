#include "h2vtol/numerics/random.hpp"

#include <cmath>

namespace h2vtol {

namespace detail {

const NormalZigguratTables& normal_ziggurat_tables() {
  static const NormalZigguratTables tables = [] {
    // Marsaglia and Tsang (2000), 256 layers: r the start of the tail, v the area of each layer.
    constexpr double r = 3.6541528853610088, v = 0.00492867323399;
    NormalZigguratTables t{};
    double f = std::exp(-0.5 * r * r);
    t.x[0] = v / f;  // the base layer: rectangle r f(r) plus the tail, as one pseudo-rectangle
    t.x[1] = r;
    for (int i = 2; i < 256; ++i) {
      // Layer i-1 (width x[i-1], heights f(x[i-1]) to f(x[i])) has area v.
      t.x[i] = std::sqrt(-2.0 * std::log(v / t.x[i - 1] + f));
      f = std::exp(-0.5 * t.x[i] * t.x[i]);
    }
    t.x[256] = 0.0;
    for (int i = 0; i <= 256; ++i) t.f[i] = std::exp(-0.5 * t.x[i] * t.x[i]);
    for (int i = 0; i < 256; ++i) t.ratio[i] = t.x[i + 1] / t.x[i];
    return t;
  }();
  return tables;
}

bool normal_ziggurat_edge(Xoshiro256StarStar& rng, const NormalZigguratTables& t, int layer,
                          double u, double& out) {
  if (layer == 0) {
    // Tail |x| > r (Marsaglia 1964): x = -ln(U1) / r, y = -ln(U2), accept if 2 y > x^2;
    // 1 - uniform01 is in (0, 1], so the logs are finite.
    constexpr double r = 3.6541528853610088;
    double x, y;
    do {
      x = -std::log(1.0 - rng.uniform01()) / r;
      y = -std::log(1.0 - rng.uniform01());
    } while (y + y < x * x);
    out = u < 0.0 ? -r - x : r + x;
    return true;
  }
  // Wedge of layer i: accept x = u x[i] if a uniform height in [f(x[i]), f(x[i+1])] is under f.
  const double x = u * t.x[layer];
  if (t.f[layer] + rng.uniform01() * (t.f[layer + 1] - t.f[layer]) < std::exp(-0.5 * x * x)) {
    out = x;
    return true;
  }
  return false;
}

}  // namespace detail

}  // namespace h2vtol
