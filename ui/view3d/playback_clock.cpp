// SPDX-License-Identifier: GPL-3.0-or-later
#include "view3d/playback_clock.h"

#include <algorithm>
#include <cmath>

namespace trajfill::ui::view3d {

void PlaybackClock::start(std::int64_t frame, double nowMs)
{
    if (m_frames <= 0)
        return;
    frame = std::clamp<std::int64_t>(frame, 0, m_frames - 1);
    if (frame >= m_frames - 1)
        frame = 0;
    m_startFrame = frame;
    m_startMs = nowMs;
    m_running = true;
}

void PlaybackClock::setSpeed(double speed, double nowMs)
{
    speed = std::clamp(speed, kMinSpeed, kMaxSpeed);
    if (m_running) {
        const std::int64_t f = frameAt(nowMs);
        m_startFrame = f;
        m_startMs = nowMs;
    }
    m_speed = speed;
}

std::int64_t PlaybackClock::frameAt(double nowMs)
{
    if (m_frames <= 0)
        return 0;
    const double advanced = std::floor(std::max(0.0, nowMs - m_startMs) * 1e-3 * m_rate * m_speed);
    const double f = static_cast<double>(m_startFrame) + advanced;
    const auto last = static_cast<double>(m_frames - 1);
    if (f <= last)
        return static_cast<std::int64_t>(f);
    if (m_loop)
        return static_cast<std::int64_t>(std::fmod(f, static_cast<double>(m_frames)));
    m_running = false;
    return m_frames - 1;
}

} // namespace trajfill::ui::view3d
