// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The embedded default model: the project's own URDF of the Franka Emika Panda with the Franka
// Hand (data/default_model/panda.urdf, written from Franka's published DH parameters and
// limits; kinematics only, no meshes and no masses), compiled into the library so that the
// program runs with no model file. Default chain: panda_link0 -> panda_link8.
#pragma once

namespace ikopt {

/// URDF text of the embedded default model.
const char* DefaultModelUrdf();
/// Human-readable name of the embedded default model.
const char* DefaultModelName();

}  // namespace ikopt
