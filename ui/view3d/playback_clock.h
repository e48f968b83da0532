// SPDX-License-Identifier: GPL-3.0-or-later
// Real-time playback: which frame to show at a given wall time, so slow drawing skips frames
// instead of slowing the motion down.
#pragma once

#include <cstdint>

namespace trajfill::ui::view3d {

class PlaybackClock
{
public:
    static constexpr double kMinSpeed = 0.1;
    static constexpr double kMaxSpeed = 4.0;

    void setFrameRate(double framesPerSecond) { m_rate = framesPerSecond > 0 ? framesPerSecond : 100.0; }
    double frameRate() const { return m_rate; }
    void setFrameCount(std::int64_t frames) { m_frames = frames > 0 ? frames : 0; }
    std::int64_t frameCount() const { return m_frames; }
    void setLoop(bool loop) { m_loop = loop; }
    bool loop() const { return m_loop; }
    double speed() const { return m_speed; }

    /// Start playing from `frame` at wall time `nowMs`. From the last frame without loop, it
    /// starts again at frame 0.
    void start(std::int64_t frame, double nowMs);
    void stop() { m_running = false; }
    bool isRunning() const { return m_running; }
    /// Change the speed (clamped to 0.1x-4x) without a jump: time counts from here.
    void setSpeed(double speed, double nowMs);

    /// The frame to show at `nowMs`: start + elapsed x rate x speed, wrapped with loop, else
    /// held at the last frame and stopped.
    std::int64_t frameAt(double nowMs);

private:
    double m_rate = 100.0;
    std::int64_t m_frames = 0;
    bool m_loop = true;
    double m_speed = 1.0;
    bool m_running = false;
    std::int64_t m_startFrame = 0;
    double m_startMs = 0.0;
};

} // namespace trajfill::ui::view3d
