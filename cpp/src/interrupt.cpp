#include "sparsecoord/interrupt.hpp"

#include "sparsecoord/errors.hpp"

namespace sparsecoord {

void poll_interrupt(const InterruptCheck& check) {
  if (check && check()) throw Interrupted();
}

}  // namespace sparsecoord
