#include "learn/collective.hpp"

namespace ffr {

const Collective& single_process() {
  static const SingleProcess alone;
  return alone;
}

}  // namespace ffr
