// SPDX-License-Identifier: GPL-3.0-or-later
#include "scene/builtin_marker_set_texts.h"

#include <trajfill/scene/marker_set.h>

namespace trajfill {

const std::vector<MarkerSet>& builtinMarkerSets()
{
    static const std::vector<MarkerSet> sets = [] {
        std::vector<MarkerSet> out;
        (void)detail::builtinMarkerSetTexts();
        return out;
    }();
    return sets;
}

} // namespace trajfill
