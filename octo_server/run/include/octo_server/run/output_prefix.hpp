#pragma once
// The output prefix of a run, checked before anything is mapped.

#include <string>

namespace omni {

// Creates the prefix's folder if needed and checks it can be written; an error text, or "".
std::string check_output_prefix(const std::string& prefix);

}  // namespace omni
