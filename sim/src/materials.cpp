#include "sim/materials.hpp"

#include <array>
#include <cmath>

namespace omni {
namespace {

struct NamedMaterial {
  const char* name;
  double reflect_db;
  double one_way_loss_db;  // infinity: opaque
};

constexpr std::array<NamedMaterial, 5> kMaterials{{
    {"metal", 0.0, INFINITY},
    {"glass", -5.5, 5.5},
    {"drywall", -12.0, 10.0},
    {"wood", -15.0, 6.0},
    {"plastic", -20.0, 1.0},
}};

double db_to_amplitude(double db) {
  return std::pow(10.0, db / 20.0);
}

}  // namespace

std::optional<Material> find_material(const std::string& name) {
  for (const NamedMaterial& m : kMaterials) {
    if (name == m.name) {
      const double two_way = std::isinf(m.one_way_loss_db) ? 0.0 : db_to_amplitude(-2.0 * m.one_way_loss_db);
      return Material{db_to_amplitude(m.reflect_db), two_way};
    }
  }
  return std::nullopt;
}

std::string material_names() {
  std::string out;
  for (const NamedMaterial& m : kMaterials) {
    if (!out.empty()) out += ", ";
    out += m.name;
  }
  return out;
}

}  // namespace omni
