// The modal formulation: a beam or plate as a floating frame with linear modes (modal_body.h).
#pragma once

#include "bodies/descriptor.h"

namespace flexmbd {

const FormulationDescriptor& modalFormulation();

}  // namespace flexmbd
