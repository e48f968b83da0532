// SPDX-License-Identifier: GPL-3.0-or-later
#include "style/method_palette.h"

#include <trajfill/fill/fill_method.h>

#include <array>

namespace trajfill::ui {

namespace {

// Sixteen colours told apart on white, none of them green (the measured trace) or red (the
// preview): blues, purples, magentas, oranges, yellows, browns, greys. Neighbours in the list
// differ most, so a short list of methods still gets well separated colours.
const std::array<QColor, 16> kColours = {
    QColor(31, 119, 180), // blue
    QColor(255, 127, 14), // orange
    QColor(148, 103, 189), // purple
    QColor(23, 190, 207), // cyan
    QColor(227, 119, 194), // pink
    QColor(120, 120, 120), // grey
    QColor(188, 160, 0), // mustard
    QColor(0, 0, 140), // navy
    QColor(170, 0, 170), // magenta
    QColor(0, 120, 140), // dark cyan
    QColor(150, 100, 0), // ochre brown
    QColor(0, 0, 0), // black
    QColor(110, 160, 230), // sky blue
    QColor(90, 30, 130), // dark violet
    QColor(255, 180, 60), // light orange
    QColor(190, 150, 210), // lilac
};

const std::array<Qt::PenStyle, 4> kDashes = { Qt::SolidLine, Qt::DashLine, Qt::DashDotLine, Qt::DotLine };

} // namespace

std::size_t MethodPalette::colourCount()
{
    return kColours.size();
}

MethodStyle MethodPalette::styleAt(std::size_t k)
{
    // Colour and dash both change from one method to the next; after every colour the dashes
    // shift by one, so all colourCount() x 4 pairs are distinct.
    const std::size_t round = k / kColours.size();
    return { kColours[k % kColours.size()], kDashes[(k + round) % kDashes.size()] };
}

MethodPalette::MethodPalette(const FillRegistry& registry)
{
    std::size_t k = 0;
    for (const auto& m : registry.methods())
        m_entries.emplace_back(m->id(), styleAt(k++));
}

const MethodPalette& MethodPalette::builtin()
{
    static const MethodPalette palette(builtinFillMethods());
    return palette;
}

MethodStyle MethodPalette::style(const std::string& id) const
{
    for (const auto& [known, style] : m_entries)
        if (known == id)
            return style;
    // Not registered (a plug-in, a test's registry): after the registered ones, by a stable hash.
    std::size_t h = 0;
    for (char c : id)
        h = h * 131 + static_cast<unsigned char>(c);
    return styleAt(m_entries.size() + h % kColours.size());
}

QPen MethodPalette::pen(const std::string& id, double width) const
{
    const MethodStyle s = style(id);
    QPen p(s.color, width);
    p.setStyle(s.dash);
    return p;
}

} // namespace trajfill::ui
