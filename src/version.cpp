#include "tethys/version.hpp"

namespace tethys {

const char* version() {
  return TETHYS_VERSION;
}

}  // namespace tethys
