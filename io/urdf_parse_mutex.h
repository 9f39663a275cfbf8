// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Internal: the one mutex every urdfdom parse of ikopt holds while urdfdom's global
// console_bridge log handler is swapped (io/urdf_loader.cc, io/collision_loader.cc).
#pragma once

#include <mutex>

namespace ikopt {

std::mutex& UrdfParseMutex();

}  // namespace ikopt
