// The solver's argument checks: a false condition is a std::invalid_argument naming what is
// wrong (Python sees a ValueError). Shared by the definition files of cpp/src/.
#pragma once

#include <stdexcept>
#include <string>

namespace riada {

inline void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace riada
