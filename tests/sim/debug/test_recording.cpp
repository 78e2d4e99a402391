// Tests of recording and rewind: replay is exact, continue-from-here keeps the past and can swap code.
#include "ks/sim/debug/recording.h"

#include "controller_fixture.h"
#include "fake_kobuki.h"

#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace ks::sim;
using namespace ks::sim::debug;

namespace {

// A template run: Play pressed at tick 5, released at tick 8, 240 ticks (19.2 s) of driving squares.
struct TemplateRun {
    std::string so;
    std::unique_ptr<ControllerModule> module;
    std::optional<StateProbe> probe;

    explicit TemplateRun(const std::string &source = ks::test::templateSourcePath())
    {
        std::string log;
        so = ks::test::buildModule(source, "-O1", &log);
        EXPECT_FALSE(so.empty()) << log;
        std::string error;
        module = ControllerModule::load(so, &error);
        EXPECT_TRUE(module) << error;
        if (!module)
            return;
        Diagnostics diags;
        probe = StateProbe::attach(source, so, module->handle(), &diags);
        EXPECT_TRUE(probe.has_value());
    }
};

Recording templateRecording()
{
    Recording rec;
    rec.addInput(8, 0, false);
    rec.addInput(5, 0, true);
    return rec;
}

std::string editedTemplate()
{
    std::ifstream in(ks::test::templateSourcePath());
    std::ostringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    const std::string from = "#define SIDE_LENGTH_MM 250";
    text.replace(text.find(from), from.size(), "#define SIDE_LENGTH_MM 1000");
    return ks::test::writeSource("template_1000.c", text);
}

} // namespace

TEST(Recording, KeepsInputsInTickOrder)
{
    const Recording rec = templateRecording();
    ASSERT_EQ(rec.inputs.size(), 2u);
    EXPECT_EQ(rec.inputs[0], (InputEvent{5, 0, true}));
    EXPECT_EQ(rec.inputs[1], (InputEvent{8, 0, false}));
    EXPECT_EQ(rec.inputsThrough(7).size(), 1u) << "only the press happens by tick 7";
}

TEST(Recording, ReplayWithAFreshControllerReproducesTheRunExactly)
{
    const Recording rec = templateRecording();
    TemplateRun a;
    ASSERT_TRUE(a.module && a.probe);
    ks::test::FakeKobuki simA(a.module->controller(), &*a.probe);
    const auto original = replayThrough(rec, 239, simA);
    ASSERT_EQ(original.size(), 240u);
    EXPECT_EQ(original[4].state, 2) << "waiting for Play before the press";
    EXPECT_EQ(original[9].state, 4) << "driving right after the release";
    bool turned = false;
    for (const auto &row : original)
        turned = turned || row.state == 5;
    EXPECT_TRUE(turned) << "the template should reach TURN within 19 s";

    TemplateRun b;
    ASSERT_TRUE(b.module && b.probe);
    ks::test::FakeKobuki simB(b.module->controller(), &*b.probe);
    const auto again = replayThrough(rec, 239, simB);
    std::string why;
    EXPECT_TRUE(ks::test::sameRows(original, again, &why)) << why;
}

TEST(Recording, RewindAndContinueReproducesTheOriginalTrace)
{
    const Recording rec = templateRecording();
    TemplateRun a;
    ASSERT_TRUE(a.module && a.probe);
    ks::test::FakeKobuki simA(a.module->controller(), &*a.probe);
    const auto original = replayThrough(rec, 239, simA);

    // Scrub back to tick 100 and continue with the same code: the rest of the run is the same.
    TemplateRun b;
    ASSERT_TRUE(b.module && b.probe);
    ks::test::FakeKobuki simB(b.module->controller(), &*b.probe);
    bool switched = false;
    const ContinueResult result = continueFrom(rec, 100, simB, [&] { switched = true; }, 139);
    EXPECT_TRUE(switched);
    std::string why;
    EXPECT_TRUE(ks::test::sameRows(original, result.rows, &why)) << why;
    EXPECT_EQ(result.recording.inputs, rec.inputs) << "all inputs were before tick 100 and are kept";
}

TEST(Recording, ContinueWithEditedCodeKeepsThePastAndChangesTheFuture)
{
    const Recording rec = templateRecording();
    TemplateRun a;
    ASSERT_TRUE(a.module && a.probe);
    ks::test::FakeKobuki simA(a.module->controller(), &*a.probe);
    const auto original = replayThrough(rec, 239, simA);
    // The first DRIVE -> TURN happens when 250 mm are done; continue from 10 ticks earlier.
    uint32_t firstTurn = 0;
    for (const auto &row : original)
        if (row.state == 5 && firstTurn == 0)
            firstTurn = row.tick;
    ASSERT_GT(firstTurn, 20u);
    const uint32_t from = firstTurn - 10;

    TemplateRun b;
    TemplateRun edited(editedTemplate());
    ASSERT_TRUE(b.module && b.probe && edited.module && edited.probe);
    ks::test::FakeKobuki sim(b.module->controller(), &*b.probe);
    const ContinueResult result = continueFrom(rec, from, sim, [&] {
        // Carry the old controller's statics over so the edited one continues in DRIVE.
        const auto copied = edited.module->copyVariablesFrom(*b.module, b.probe->allVariableNames());
        EXPECT_EQ(copied.size(), 4u);
        sim.setController(edited.module->controller());
    }, 50);
    ASSERT_EQ(result.rows.size(), from + 51u);
    const std::vector<TraceRow> past(original.begin(), original.begin() + from + 1);
    const std::vector<TraceRow> replayedPast(result.rows.begin(), result.rows.begin() + from + 1);
    std::string why;
    EXPECT_TRUE(ks::test::sameRows(past, replayedPast, &why)) << "rows 0.." << from << ": " << why;
    // The edited controller reads its own probe: it keeps driving where the old one turned.
    EXPECT_EQ(edited.probe->name(edited.probe->read()), "DRIVE")
        << "with 1000 mm sides the robot is still driving 50 ticks after the switch";
    EXPECT_EQ(result.rows.back().leftCmd_mm_s, 100);
    EXPECT_EQ(result.rows.back().rightCmd_mm_s, 100) << "both wheels forward: still driving";
    EXPECT_EQ(original[from + 20].rightCmd_mm_s, -100) << "the original was turning by then";
}
