// SPDX-License-Identifier: GPL-3.0-or-later
#include "fill/methods.h"

namespace trajfill {

void registerBuiltinFillMethods(FillRegistry& registry)
{
    registry.add(makeLinearFill());
}

} // namespace trajfill
