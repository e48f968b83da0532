// SPDX-License-Identifier: GPL-3.0-or-later
// Factories of the built-in fill methods (private to core).
#pragma once

#include <trajfill/fill/fill_method.h>

#include <memory>

namespace trajfill {

std::unique_ptr<FillMethod> makeLinearFill();

} // namespace trajfill
