// bump_turn.h - a small bump-and-turn controller (reverse, then turn away) with resettable state.
#pragma once

#include "KobukiSensorType.h"

namespace ks::sim::test {

/** State of the bump-and-turn controller; reset it before each run. */
struct BumpTurnState {
    enum Mode { Forward, Reverse, Turn } mode = Forward;
    int callsLeft = 0;
    int turnSign = 1;
};
inline BumpTurnState g_bumpTurn;

/** Forward at 150 mm/s; on a bump, cliff or wheel drop: back up 6 calls, turn away 8 calls. */
inline void bumpTurnController(const int16_t, const int32_t, const int32_t, const KobukiSensors_t s,
                               const accelerometer_t, int16_t *const right, int16_t *const left,
                               const bool)
{
    BumpTurnState &st = g_bumpTurn;
    const auto &b = s.bumps_wheelDrops;
    const bool hitLeft = b.bumpLeft || s.cliffLeft || b.wheeldropLeft;
    const bool hitRight = b.bumpRight || s.cliffRight || b.wheeldropRight;
    const bool hit = hitLeft || hitRight || b.bumpCenter || s.cliffCenter;
    if (st.mode == BumpTurnState::Forward && hit) {
        st.mode = BumpTurnState::Reverse;
        st.callsLeft = 6;
        st.turnSign = hitLeft ? -1 : 1;   // turn away from the side that saw it
    } else if (st.mode != BumpTurnState::Forward && --st.callsLeft <= 0) {
        if (st.mode == BumpTurnState::Reverse) {
            st.mode = BumpTurnState::Turn;
            st.callsLeft = 8;
        } else {
            st.mode = BumpTurnState::Forward;
        }
    }
    switch (st.mode) {
    case BumpTurnState::Forward: *left = 150; *right = 150; break;
    case BumpTurnState::Reverse: *left = -100; *right = -100; break;
    case BumpTurnState::Turn:
        *left = static_cast<int16_t>(-100 * st.turnSign);
        *right = static_cast<int16_t>(100 * st.turnSign);
        break;
    }
}

} // namespace ks::sim::test
