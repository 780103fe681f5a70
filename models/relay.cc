#include "models/relay.h"

#include <array>

namespace obsverify {
namespace {

using P = Parameter<RelayConfig>;

constexpr std::array<std::string_view, 3> kSchemeNames{"sign", "bl", "implicit"};

std::array<P, 6> MakeTable() {
  P scheme;
  scheme.row.name = scheme.row.key = scheme.row.flag = "scheme";
  scheme.row.type = ParameterType::kChoice;
  scheme.row.default_text = "sign";
  scheme.row.help =
      "how sign(x) is discretised: sign (as it is), bl (boundary layer sat(x / phi)), implicit "
      "(the implicit Euler map)";
  scheme.row.choices = "sign,bl,implicit";
  scheme.get_text = [](const RelayConfig& c) { return std::string(RelaySchemeName(c.scheme)); };
  scheme.set_text = [](RelayConfig& c, std::string_view w) {
    for (std::size_t i = 0; i < kSchemeNames.size(); ++i) {
      if (kSchemeNames[i] == w) {
        c.scheme = static_cast<RelayScheme>(i);
        return true;
      }
    }
    return false;
  };

  P k{RealRow("k", "1", "1/s", "relay gain: x' = -k sign(x) + d(t)")};
  k.row.positive = true;
  k.get = [](const RelayConfig& c) { return c.k; };
  k.set = [](RelayConfig& c, double v) { c.k = v; };

  P x0{RealRow("x0", "1", "", "initial state x(0)")};
  x0.get = [](const RelayConfig& c) { return c.x0; };
  x0.set = [](RelayConfig& c, double v) { c.x0 = v; };

  P nu{RealRow("nu", "5", "1/s",
               "boundary-layer width per unit step, phi = nu h (stable for nu > k / 2)")};
  nu.row.positive = true;
  nu.row.schemes = "bl";
  nu.get = [](const RelayConfig& c) { return c.nu; };
  nu.set = [](RelayConfig& c, double v) { c.nu = v; };

  P d_amp{RealRow("d_amp", "0", "1/s", "disturbance amplitude: d(t) = d_amp sin(d_freq t)")};
  d_amp.row.flag = "d-amp";
  d_amp.row.min = 0;
  d_amp.get = [](const RelayConfig& c) { return c.d_amp; };
  d_amp.set = [](RelayConfig& c, double v) { c.d_amp = v; };

  P d_freq{RealRow("d_freq", "1", "rad/s", "disturbance angular frequency")};
  d_freq.row.flag = "d-freq";
  d_freq.row.min = 0;
  d_freq.get = [](const RelayConfig& c) { return c.d_freq; };
  d_freq.set = [](RelayConfig& c, double v) { c.d_freq = v; };

  return {scheme, k, x0, nu, d_amp, d_freq};
}

}  // namespace

std::string_view RelaySchemeName(RelayScheme scheme) {
  return kSchemeNames[static_cast<std::size_t>(scheme)];
}

std::span<const Parameter<RelayConfig>> RelayParameters() {
  static const std::array<P, 6> table = MakeTable();
  return table;
}

bool RelayConfigIsValid(const RelayConfig& /*config*/, std::string* error) {
  // The rows carry every check (k > 0, nu > 0, d_amp >= 0, d_freq >= 0); nu <= k / 2 is
  // accepted on purpose: the unstable boundary layer is a result, not a mistake.
  error->clear();
  return true;
}

}  // namespace obsverify
