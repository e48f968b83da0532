// SPDX-License-Identifier: GPL-3.0-or-later
#include <trajfill/model/trial.h>
#include <trajfill/scene/vertical_axis.h>

namespace trajfill {

std::string VerticalAxis::toString() const
{
    std::string s = sign < 0 ? "-" : "+";
    s += static_cast<char>('X' + axis);
    return s;
}

VerticalAxis detectVerticalAxis(const Trial& trial, const MarkerSet* set, std::size_t maxFrames)
{
    (void)trial;
    (void)set;
    (void)maxFrames;
    return {};
}

} // namespace trajfill
