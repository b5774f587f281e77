#pragma once
// Radar properties of the scene materials at 60 GHz, as echo-amplitude factors relative to metal.

#include <optional>
#include <string>

namespace omni {

struct Material {
  // Amplitude of the backscattered echo relative to metal of the same shape (metal = 1).
  double reflectivity = 1.0;
  // Amplitude factor of an echo whose path crosses this material twice (out and back).
  double two_way_transmission = 0.0;
};

// Chosen values (amplitude dB = 20 log10):
//   metal    reflect   0 dB, opaque
//   glass    reflect  -5.5 dB, one-way loss 5.5 dB (thesis, ref [54]) -> two-way -11 dB
//   drywall  reflect -12 dB, one-way loss 10 dB -> two-way -20 dB
//   wood     reflect -15 dB, one-way loss 6 dB -> two-way -12 dB
//   plastic  reflect -20 dB, one-way loss 1 dB -> two-way -2 dB
// Returns std::nullopt for an unknown name.
std::optional<Material> find_material(const std::string& name);

// The known names, comma separated, for error messages.
std::string material_names();

}  // namespace omni
