// SPDX-License-Identifier: GPL-3.0-or-later
#include "fill/methods.h"

namespace trajfill {

void registerBuiltinFillMethods(FillRegistry& registry)
{
    // Single-marker methods, the founding paper's first.
    registry.add(makeLinearFill());
    registry.add(makeLagrange2Fill());
    registry.add(makeLagrange5Fill());
    registry.add(makeLagrangeFill());
    registry.add(makePolynomialFill());
    registry.add(makeCubicSplineFill());
    registry.add(makePchipFill());
    registry.add(makeMakimaFill());
    registry.add(makeWoltringFill());
    // Inter-marker methods.
    registry.add(makePatternFill());
    registry.add(makeRigidBodyFill());
    registry.add(makePcaFill());
    registry.add(makeKalmanFill());
    registry.add(makeLocalPcaFill());
    // Chooses among all of the above, per gap.
    registry.add(makeAutoFill());
}

} // namespace trajfill
