#include "e2coop/types.hpp"

namespace e2coop {

const char* toString(Mode mode) { return mode == Mode::Avoiding ? "avoiding" : "nominal"; }

}  // namespace e2coop
