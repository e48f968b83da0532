// SPDX-License-Identifier: GPL-3.0-or-later
// Shared set-up for the editor's QtTest binaries.
#pragma once

#include <trajfill/model/trial.h>

#include <QCoreApplication>
#include <QStandardPaths>

#include <cstring>
#include <vector>

namespace trajfill::test {

/// Keep tests away from the user's settings.
inline void isolateSettings()
{
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("TrajFillTests"));
    QCoreApplication::setApplicationName(QStringLiteral("TrajFillTests"));
}

/// Bit-for-bit equality of two double arrays (NaN payloads and signed zeros included).
inline bool sameBits(const std::vector<double>& a, const std::vector<double>& b)
{
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

inline bool sameTrajectory(const Trajectory& a, const Trajectory& b)
{
    return sameBits(a.x, b.x) && sameBits(a.y, b.y) && sameBits(a.z, b.z) && a.valid == b.valid
        && a.residual.size() == b.residual.size()
        && (a.residual.empty()
            || std::memcmp(a.residual.data(), b.residual.data(), a.residual.size() * sizeof(float)) == 0)
        && a.cameraMask == b.cameraMask;
}

} // namespace trajfill::test
