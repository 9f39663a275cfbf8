// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/urdf_parse_mutex.h"

namespace ikopt {

std::mutex& UrdfParseMutex() {
  static std::mutex m;
  return m;
}

}  // namespace ikopt
