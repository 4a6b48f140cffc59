// The ANCF formulations: beams as cables (ancf_cable.h) or full beams (ancf_beam.h), plates as
// 4-node plates (ancf_plate.h).
#pragma once

#include "bodies/descriptor.h"

namespace flexmbd {

const FormulationDescriptor& ancfCableFormulation();
const FormulationDescriptor& ancfBeamFormulation();
const FormulationDescriptor& ancfPlateFormulation();

}  // namespace flexmbd
