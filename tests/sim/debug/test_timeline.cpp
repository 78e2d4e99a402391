// Tests of the timeline data: state band, event marks at rising edges, scrubbing by time.
#include "ks/sim/debug/timeline.h"

#include "scripted_rows.h"
#include <gtest/gtest.h>

using namespace ks::sim;
using namespace ks::sim::debug;

namespace {

std::vector<TraceRow> rows()
{
    return ks::test::scriptedRows(20, [](uint32_t k, TraceRow &r) {
        r.state = k < 3 ? 0 : k < 12 ? 4 : 5;
        r.sensors.buttons.B0 = k == 1 || k == 2;
        r.sensors.bumps_wheelDrops.bumpLeft = k >= 10 && k <= 13;
        r.sensors.bumps_wheelDrops.bumpCenter = k == 11;
        r.sensors.cliffRight = k == 15;
        if (k == 18)
            r.events = kEventFell;
    });
}

} // namespace

TEST(Timeline, MergesTicksIntoStateSpans)
{
    const auto data = rows();
    const auto spans = stateSpans(data);
    ASSERT_EQ(spans.size(), 3u);
    EXPECT_EQ(spans[1].state, 4);
    EXPECT_EQ(spans[1].firstTick, 3u);
    EXPECT_EQ(spans[1].lastTick, 11u);
    EXPECT_DOUBLE_EQ(spans[1].end_s, 0.88);
    EXPECT_EQ(spans[2].lastTick, 19u) << "the last span runs to the last row";
}

TEST(Timeline, MarksEventsWhereTheyStart)
{
    const auto data = rows();
    const auto marks = timelineMarks(data, {"INITIAL", "", "", "", "DRIVE", "TURN"});
    std::vector<std::string> labels;
    for (const auto &m : marks)
        labels.push_back(std::to_string(m.tick) + " " + m.label);
    const std::vector<std::string> want = {"1 B0 pressed", "3 B0 released", "3 INITIAL -> DRIVE",
                                           "10 bump left", "11 bump centre", "12 DRIVE -> TURN",
                                           "15 cliff right", "18 fell off the floor"};
    EXPECT_EQ(labels, want) << "a bump held for 4 ticks is one mark; each new sector is its own";
}

TEST(Timeline, FindsTheRowToScrubTo)
{
    const auto data = rows();
    EXPECT_EQ(rowAtTime(data, 0.0), 0u);
    EXPECT_EQ(rowAtTime(data, 0.5), 6u) << "0.48 s is the last tick at or before 0.5 s";
    EXPECT_EQ(rowAtTime(data, 100.0), 19u);
    EXPECT_EQ(rowAtTime(data, -1.0), 0u);
    EXPECT_EQ(rowAtTime({}, 1.0), 0u);
    // Two seconds back from a stop at tick 19 (1.52 s) is clamped to the start.
    EXPECT_EQ(rowAtTime(data, data.back().t_s - 2.0), 0u);
}
