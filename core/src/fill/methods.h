// SPDX-License-Identifier: GPL-3.0-or-later
// Factories of the built-in fill methods (private to core).
#pragma once

#include <trajfill/fill/fill_method.h>

#include <memory>

namespace trajfill {

std::unique_ptr<FillMethod> makeLinearFill();
std::unique_ptr<FillMethod> makeLagrange2Fill();
std::unique_ptr<FillMethod> makeLagrange5Fill();
std::unique_ptr<FillMethod> makeLagrangeFill();
std::unique_ptr<FillMethod> makePolynomialFill();
std::unique_ptr<FillMethod> makeCubicSplineFill();
std::unique_ptr<FillMethod> makePchipFill();
std::unique_ptr<FillMethod> makeMakimaFill();
std::unique_ptr<FillMethod> makeWoltringFill();
std::unique_ptr<FillMethod> makePatternFill();
std::unique_ptr<FillMethod> makeRigidBodyFill();
std::unique_ptr<FillMethod> makePcaFill();
std::unique_ptr<FillMethod> makeKalmanFill();
std::unique_ptr<FillMethod> makeLocalPcaFill();
std::unique_ptr<FillMethod> makeAutoFill();

} // namespace trajfill
