// Rewind and continue on the real Simulation: traces reproduce bit for bit (traceHash).
#include "ks/sim/debug/recording.h"
#include "ks/sim/debug/session.h"
#include "ks/sim/debug/state_probe.h"

#include "controller_fixture.h"

#include <algorithm>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace ks::sim;
using namespace ks::sim::debug;

namespace {

// A fresh load of a compiled controller in a Simulation, with its state probe wired to the rows.
class ModuleSource final : public TickSource {
public:
    ModuleSource(const Recording &rec, const std::string &source, const std::string &so)
    {
        std::string error;
        m_module = ControllerModule::load(so, &error);
        EXPECT_TRUE(m_module) << error;
        Diagnostics diags;
        m_probe = std::make_unique<StateProbe>(*StateProbe::attach(source, so, m_module->handle(), &diags));
        m_sim = std::make_unique<SimulationSource>(rec, m_module->controller());
        m_sim->setStateProbe(&StateProbe::readThunk, m_probe.get());
        m_sim->setVariableReader([p = m_probe.get()](std::vector<double> *v) { p->readVariables(v); });
    }

    TraceRow tick() override { return m_sim->tick(); }
    void setButton(int button, bool down) override { m_sim->setButton(button, down); }
    void readVariables(std::vector<double> *values) override { m_sim->readVariables(values); }

    // Swaps in other code with this one's statics (continue from here after an edit).
    void switchTo(const std::string &source, const std::string &so)
    {
        std::string error;
        auto next = ControllerModule::load(so, &error);
        ASSERT_TRUE(next) << error;
        next->copyVariablesFrom(*m_module, m_probe->allVariableNames());
        Diagnostics diags;
        auto probe = std::make_unique<StateProbe>(*StateProbe::attach(source, so, next->handle(), &diags));
        m_sim->setController(next->controller());
        m_sim->setStateProbe(&StateProbe::readThunk, probe.get());
        m_sim->setVariableReader([p = probe.get()](std::vector<double> *v) { p->readVariables(v); });
        m_retired.push_back(std::move(m_module));
        m_retiredProbes.push_back(std::move(m_probe));
        m_module = std::move(next);
        m_probe = std::move(probe);
    }

private:
    std::unique_ptr<ControllerModule> m_module;
    std::unique_ptr<StateProbe> m_probe;
    std::unique_ptr<SimulationSource> m_sim;
    std::vector<std::unique_ptr<ControllerModule>> m_retired;
    std::vector<std::unique_ptr<StateProbe>> m_retiredProbes;
};

struct SimFixture {
    std::string source = ks::test::templateSourcePath();
    std::string so;
    Recording rec;

    SimFixture()
    {
        std::string log;
        so = ks::test::buildModule(source, "-O1", &log);
        EXPECT_FALSE(so.empty()) << log;
        Diagnostics diags;
        auto world = resolveWorld("obstacle-front", diags);
        EXPECT_TRUE(world.has_value()) << (diags.empty() ? "" : diags[0].format());
        if (world)
            rec.world = *world;
        rec.config.seed = 7;              // with noise: the seed is part of the snapshot
        rec.config.presses = {PressDef{0, 0.4, 0.25}};
        rec.addInput(120, 0, true);       // the user pauses at tick 120 ...
        rec.addInput(126, 0, false);      // ... and resumes
        rec.addInput(140, 0, true);
        rec.addInput(143, 0, false);
    }

    std::string editedSource(const std::string &sideLength) const
    {
        std::ifstream in(source);
        std::ostringstream text;
        text << in.rdbuf();
        std::string s = text.str();
        s.replace(s.find("#define SIDE_LENGTH_MM 250"), 26, "#define SIDE_LENGTH_MM " + sideLength);
        return ks::test::writeSource("template_" + sideLength + ".c", s);
    }
};

std::vector<TraceRow> prefix(const std::vector<TraceRow> &rows, size_t n)
{
    return std::vector<TraceRow>(rows.begin(), rows.begin() + static_cast<long>(std::min(n, rows.size())));
}

} // namespace

TEST(RecordingSim, RewindAndContinueReproducesTheOriginalTraceHash)
{
    SimFixture fx;
    ASSERT_FALSE(fx.so.empty());
    ModuleSource a(fx.rec, fx.source, fx.so);
    const auto original = replayThrough(fx.rec, 299, a);
    ASSERT_EQ(original.size(), 300u);
    bool sawTurn = false, sawPause = false;
    for (const TraceRow &r : original) {
        sawTurn = sawTurn || r.state == 5;
        sawPause = sawPause || r.state == 1;
    }
    EXPECT_TRUE(sawTurn) << "the template should turn within 24 s";
    EXPECT_TRUE(sawPause) << "the recorded pause at tick 120 should reach the controller";

    for (uint32_t from : {0u, 100u, 123u, 250u}) {
        ModuleSource b(fx.rec, fx.source, fx.so);
        const ContinueResult result = continueFrom(fx.rec, from, b, {}, 299 - from);
        EXPECT_EQ(traceHash(result.rows), traceHash(original))
            << "rewinding to tick " << from << " and continuing should give the same trace";
    }

    // Dropping the recorded pause (tick 120..126) rewrites the future from there on only.
    ModuleSource c(fx.rec, fx.source, fx.so);
    const ContinueResult rewritten = continueFrom(fx.rec, 110, c, {}, 189, {}, LaterInputs::Drop);
    EXPECT_EQ(rewritten.recording.inputs.size(), 0u) << "every recorded input was after tick 110";
    EXPECT_EQ(traceHash(prefix(rewritten.rows, 111)), traceHash(prefix(original, 111)));
    EXPECT_NE(traceHash(rewritten.rows), traceHash(original)) << "without the pause the run differs";
    EXPECT_TRUE(std::none_of(rewritten.rows.begin(), rewritten.rows.end(),
                             [](const TraceRow &r) { return r.state == 1; }))
        << "without the recorded press the controller never pauses";
}

TEST(RecordingSim, ContinueWithEditedCodeKeepsRowsUpToTheSwitch)
{
    SimFixture fx;
    ASSERT_FALSE(fx.so.empty());
    ModuleSource a(fx.rec, fx.source, fx.so);
    const auto original = replayThrough(fx.rec, 299, a);
    uint32_t firstTurn = 0;
    for (const TraceRow &r : original)
        if (r.state == 5 && firstTurn == 0)
            firstTurn = r.tick;
    ASSERT_GT(firstTurn, 30u);

    const std::string edited = fx.editedSource("400");
    std::string log;
    const std::string editedSo = ks::test::buildModule(edited, "-O1", &log);
    ASSERT_FALSE(editedSo.empty()) << log;
    const uint32_t from = firstTurn - 25;   // two seconds back at 80 ms
    ModuleSource b(fx.rec, fx.source, fx.so);
    const ContinueResult result = continueFrom(fx.rec, from, b, [&] { b.switchTo(edited, editedSo); }, 100);
    ASSERT_EQ(result.rows.size(), from + 101u);
    EXPECT_EQ(traceHash(prefix(result.rows, from + 1)), traceHash(prefix(original, from + 1)))
        << "rows 0.." << from << " are the original ones";
    EXPECT_NE(traceHash(prefix(result.rows, firstTurn + 1)), traceHash(prefix(original, firstTurn + 1)))
        << "with the edit the robot no longer turns at tick " << firstTurn;
    EXPECT_EQ(result.rows[firstTurn].state, 4) << "still in DRIVE where the original turned";
}

TEST(RecordingSim, SessionStopsAtTheTurnOnTheRealSimulator)
{
    SimFixture fx;
    ASSERT_FALSE(fx.so.empty());
    DebugSession session(fx.rec, [&](const Recording &r) {
        return std::make_unique<ModuleSource>(r, fx.source, fx.so);
    });
    session.breakpoints().addTransition(4, 5);
    const auto hits = session.run(1000);
    ASSERT_EQ(hits.size(), 1u) << "the template turns after its first side";
    const TraceRow &row = session.rows().back();
    EXPECT_EQ(row.tick, hits[0].tick);
    EXPECT_EQ(row.state, 5);
    EXPECT_GE(std::abs(row.netDistance), 250) << "DRIVE -> TURN needs 250 mm";
    ASSERT_EQ(session.variables().size(), 3u) << "the template's other statics are read each tick";
}
