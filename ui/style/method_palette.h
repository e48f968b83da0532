// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QColor>
#include <QPen>

#include <string>
#include <vector>

namespace trajfill {
class FillRegistry;
}

namespace trajfill::ui {

/// How one fill method is drawn wherever methods are drawn side by side (the compare overlays,
/// the evaluation plot and its exported figures): its own colour and dash style.
struct MethodStyle
{
    QColor color;
    Qt::PenStyle dash = Qt::SolidLine;

    bool operator==(const MethodStyle& o) const { return color == o.color && dash == o.dash; }
};

/// One palette for every registered fill method, in registry order, so a method has the same
/// look in every view. Green and red are never used: they are the measured trace and the preview.
class MethodPalette
{
public:
    /// The palette of builtinFillMethods().
    static const MethodPalette& builtin();
    explicit MethodPalette(const FillRegistry& registry);

    /// The style of a method by id; an unknown id gets a style after those of the registry.
    MethodStyle style(const std::string& id) const;
    /// The pen for a method's curve.
    QPen pen(const std::string& id, double width = 1.8) const;
    /// Every registered method's id in registry order, with its style.
    const std::vector<std::pair<std::string, MethodStyle>>& entries() const { return m_entries; }

    /// The k-th style of the sequence the palette hands out (distinct for every k below
    /// colourCount() x dash styles).
    static MethodStyle styleAt(std::size_t k);
    static std::size_t colourCount();

private:
    std::vector<std::pair<std::string, MethodStyle>> m_entries;
};

} // namespace trajfill::ui
