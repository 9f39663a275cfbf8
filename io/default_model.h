// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The embedded default model: a copy of the Franka Emika Panda URDF (data/panda, Apache-2.0,
// see data/panda/LICENSE and SOURCE.txt), compiled into the library so that the program runs
// with no model file. Default chain: panda_link0 -> panda_link8.
#pragma once

namespace ikopt {

/// URDF text of the embedded default model.
const char* DefaultModelUrdf();
/// Human-readable name of the embedded default model.
const char* DefaultModelName();

}  // namespace ikopt
