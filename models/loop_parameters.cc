#include "models/loop_parameters.h"

#include <string>

namespace obsverify {
namespace {

constexpr std::string_view kSta = "sta-sign,sta-bl,sta-implicit";

bool IsRig(const PlantParams& p) {
  const PlantParams rig = PlantParams::Rig();
  return p.J == rig.J && p.th1 == rig.th1 && p.th2 == rig.th2 && p.mlg == rig.mlg &&
         p.vt == rig.vt && p.u_max == rig.u_max;
}

// The rows in the order their notes appear when given for another scheme.
// clang-format off
const Parameter<LoopConfig> kLoopParameters[] = {
    {.row = {.name = "scheme", .key = "scheme", .flag = "scheme", .type = ParameterType::kChoice,
             .help = "Observer and its discretisation",
             .choices = "ii,sta-sign,sta-bl,sta-implicit",
             .required = true},
     .get_text = [](const LoopConfig& c) { return std::string(SchemeName(c.scheme)); },
     .set_text = [](LoopConfig& c, std::string_view w) {
       const auto s = ParseScheme(w);
       if (s) c.scheme = *s;
       return s.has_value();
     }},
    // Before `reference`: the rig's plant brings its own reference, which `reference` overrides.
    {.row = {.name = "plant", .key = "plant", .flag = "plant", .type = ParameterType::kChoice,
             .default_text = "pendulum",
             .help = "Plant: the paper's pendulum, or the identified hardware rig (which also sets "
                     "the reference to multisine)",
             .choices = "pendulum,rig"},
     .get_text = [](const LoopConfig& c) {
       return std::string(IsRig(c.plant) ? "rig" : "pendulum");
     },
     .set_text = [](LoopConfig& c, std::string_view w) {
       if (w == "rig") {
         c.plant = PlantParams::Rig();
         c.reference = ReferenceKind::kMultisine;
       } else if (w == "pendulum") {
         c.plant = PlantParams::Pendulum();
       } else {
         return false;
       }
       return true;
     }},
    {.row = {.name = "reference", .key = "reference", .flag = "reference",
             .type = ParameterType::kChoice, .default_text = "the plant's",
             .help = "Reference trajectory", .choices = "paper,multisine"},
     .get_text = [](const LoopConfig& c) { return std::string(ReferenceKindName(c.reference)); },
     .set_text = [](LoopConfig& c, std::string_view w) {
       const auto r = ParseReferenceKind(w);
       if (r) c.reference = *r;
       return r.has_value();
     }},
    {.row = {.name = "kp", .key = "kp", .flag = "kp",
             .help = "Proportional gain of the tracking law", .axis = true, .required = true},
     .get = [](const LoopConfig& c) { return c.gains.kp; },
     .set = [](LoopConfig& c, double v) { c.gains.kp = v; }},
    {.row = {.name = "kv", .key = "kv", .flag = "kv",
             .help = "Derivative gain of the tracking law", .axis = true, .required = true},
     .get = [](const LoopConfig& c) { return c.gains.kv; },
     .set = [](LoopConfig& c, double v) { c.gains.kv = v; }},
    {.row = {.name = "L", .key = "L", .flag = "L", .default_text = "15",
             .help = "STA gain bound: kps = 1.5 sqrt(L), kis = 1.1 L", .schemes = kSta,
             .axis = true, .positive = true},
     .get = [](const LoopConfig& c) { return c.L; },
     .set = [](LoopConfig& c, double v) { c.L = v; }},
    {.row = {.name = "nu", .key = "nu", .flag = "nu", .default_text = "5",
             .help = "Boundary-layer factor: sigma = tanh(eo / (nu h))", .schemes = "sta-bl",
             .axis = true, .positive = true},
     .get = [](const LoopConfig& c) { return c.nu; },
     .set = [](LoopConfig& c, double v) { c.nu = v; }},
    {.row = {.name = "xh2_0", .key = "xh2_0", .flag = "xh2-0", .default_text = "0", .unit = "rad/s",
             .help = "Initial velocity estimate xh2(0)", .axis = true},
     .get = [](const LoopConfig& c) { return c.xh2_0; },
     .set = [](LoopConfig& c, double v) { c.xh2_0 = v; }},
    {.row = {.name = "prior", .key = "prior", .flag = "prior", .type = ParameterType::kPair,
             .default_text = "the plant's (th1, th2)", .help = "STA friction prior a,b",
             .schemes = kSta},
     .get_pair = [](const LoopConfig& c) { return c.EffectivePrior(); },
     .set_pair = [](LoopConfig& c, std::array<double, 2> v) { c.prior = v; }},
    {.row = {.name = "eo_0", .key = "eo_0", .flag = "eo-0", .default_text = "0", .unit = "rad",
             .help = "STA initial output error xh1(0) - x1(0)", .schemes = kSta, .axis = true},
     .get = [](const LoopConfig& c) { return c.eo_0; },
     .set = [](LoopConfig& c, double v) { c.eo_0 = v; }},
    {.row = {.name = "thh_0", .key = "thh_0", .flag = "thh-0", .type = ParameterType::kPair,
             .default_text = "0,0", .help = "I&I initial parameter estimate a,b",
             .schemes = "ii"},
     .get_pair = [](const LoopConfig& c) { return c.thh_0; },
     .set_pair = [](LoopConfig& c, std::array<double, 2> v) { c.thh_0 = v; }},
    {.row = {.name = "k1", .key = "k1", .flag = "k1", .default_text = "1", .help = "I&I gain k1",
             .schemes = "ii", .axis = true, .positive = true},
     .get = [](const LoopConfig& c) { return c.k1; },
     .set = [](LoopConfig& c, double v) { c.k1 = v; }},
    {.row = {.name = "gamma", .key = "gamma", .flag = "gamma", .type = ParameterType::kPair,
             .default_text = "0.03,1", .help = "I&I adaptation gains g1,g2", .schemes = "ii",
             .min = 0},
     .get_pair = [](const LoopConfig& c) { return c.gamma; },
     .set_pair = [](LoopConfig& c, std::array<double, 2> v) { c.gamma = v; }},
};
// clang-format on

constexpr FieldRow kLoopFields[] = {
    {"LoopConfig::gains.kp", "kp"}, {"LoopConfig::gains.kv", "kv"}, {"LoopConfig::L", "L"},
    {"LoopConfig::nu", "nu"},       {"LoopConfig::layer_h", "dt"},  {"LoopConfig::xh2_0", "xh2_0"},
    {"LoopConfig::eo_0", "eo_0"},   {"LoopConfig::prior", "prior"}, {"LoopConfig::thh_0", "thh_0"},
    {"LoopConfig::k1", "k1"},       {"LoopConfig::gamma", "gamma"},
};

}  // namespace

std::span<const FieldRow> LoopFields() { return kLoopFields; }

std::span<const Parameter<LoopConfig>> LoopParameters() { return kLoopParameters; }

const Parameter<LoopConfig>* FindLoopParameter(std::string_view name) {
  return FindParameter(LoopParameters(), name);
}

}  // namespace obsverify
