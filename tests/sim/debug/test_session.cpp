// Tests of the debugging session: stop at a breakpoint, step, why-not, scrub back, edit, continue.
#include "ks/sim/debug/session.h"
#include "ks/sim/debug/state_probe.h"
#include "ks/sim/debug/why_not.h"

#include "controller_fixture.h"
#include "fake_kobuki.h"

#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace ks::sim;
using namespace ks::sim::debug;

namespace {

// A fresh template controller (own statics, own probe) on the fake Kobuki.
class TemplateSource final : public TickSource {
public:
    TemplateSource(const std::string &source, const std::string &so) { load(source, so); }

    TraceRow tick() override { return m_sim->tick(); }
    void setButton(int button, bool down) override { m_sim->setButton(button, down); }
    void readVariables(std::vector<double> *values) override { m_sim->readVariables(values); }

    // Continue with other code from the current situation: its statics copied from the old one.
    void switchTo(const std::string &source, const std::string &so)
    {
        auto oldModule = std::move(m_module);
        auto oldProbe = std::move(m_probe);
        load(source, so);
        m_module->copyVariablesFrom(*oldModule, oldProbe->allVariableNames());
        m_retired.push_back(std::move(oldModule));
    }
    const StateProbe &probe() const { return *m_probe; }

private:
    void load(const std::string &source, const std::string &so)
    {
        std::string error;
        m_module = ControllerModule::load(so, &error);
        EXPECT_TRUE(m_module) << error;
        Diagnostics diags;
        m_probe = std::make_unique<StateProbe>(*StateProbe::attach(source, so, m_module->handle(), &diags));
        if (!m_sim)
            m_sim = std::make_unique<ks::test::FakeKobuki>(m_module->controller(), m_probe.get());
        m_sim->setController(m_module->controller());
        m_sim->setProbe(m_probe.get());
    }

    std::unique_ptr<ControllerModule> m_module;
    std::unique_ptr<StateProbe> m_probe;
    std::unique_ptr<ks::test::FakeKobuki> m_sim;
    std::vector<std::unique_ptr<ControllerModule>> m_retired;
};

struct Fixture {
    std::string source = ks::test::templateSourcePath();
    std::string so;
    ExprOptions options;

    Fixture()
    {
        std::string log;
        so = ks::test::buildModule(source, "-O1", &log);
        EXPECT_FALSE(so.empty()) << log;
        TemplateSource probeOnly(source, so);
        options.stateNames = probeOnly.probe().names();
        options.variables = probeOnly.probe().variableDecls();
    }

    DebugSession::SourceFactory factory() const
    {
        return [src = source, lib = so](const Recording &) { return std::make_unique<TemplateSource>(src, lib); };
    }
};

} // namespace

TEST(Session, StopsStepsExplainsAndContinues)
{
    Fixture fx;
    ASSERT_FALSE(fx.so.empty());
    DebugSession session(Recording{}, fx.factory(), fx.options);
    ExprError error;
    const int pressed = session.breakpoints().addCondition("sensors.buttons.B0", &error);
    const int turn = session.breakpoints().addEnterState(5);
    ASSERT_GT(pressed, 0) << error.message;

    EXPECT_TRUE(session.run(5).empty()) << "nothing happens before Play";
    session.setButton(0, true);                    // the user clicks Play at tick 5
    auto hits = session.run(100);
    ASSERT_EQ(hits.size(), 1u);
    EXPECT_EQ(hits[0].breakpointId, pressed);
    EXPECT_EQ(hits[0].tick, 5u) << "the press is seen by the very next tick";

    session.setButton(0, false);
    hits = session.step();                         // tick 6 sees the release
    EXPECT_EQ(session.nextTick(), 7u);
    EXPECT_EQ(session.rows().back().state, 4) << "released: DRIVE";
    EXPECT_TRUE(hits.empty());

    // While driving: why has DRIVE -> TURN not fired yet?
    const TraceRow &now = session.rows().back();
    const auto report = whyNot("DRIVE", {{"TURN", "abs(netDistance - distanceAtManeuverStart) >= 250", 1}},
                               ExprEnv(&now, true, session.variables()), fx.options);
    ASSERT_EQ(report.entries.size(), 1u);
    EXPECT_EQ(report.entries[0].verdict, GuardVerdict::False);
    EXPECT_NE(report.entries[0].line.find("distanceAtManeuverStart = 0"), std::string::npos)
        << report.entries[0].line;

    hits = session.run(1000);
    ASSERT_EQ(hits.size(), 1u);
    EXPECT_EQ(hits[0].breakpointId, turn);
    EXPECT_NEAR(hits[0].tick, 6 + 32, 1.0) << "250 mm at 8 mm per tick after the release at tick 6";
    EXPECT_EQ(session.breakpoints().find(turn)->hitCount, 1u);
}

TEST(Session, ScrubBackEditTheGuardAndContinueFromThere)
{
    Fixture fx;
    ASSERT_FALSE(fx.so.empty());
    Recording rec;
    rec.addInput(3, 0, true);
    rec.addInput(5, 0, false);
    DebugSession session(rec, fx.factory(), fx.options);
    session.breakpoints().addTransition(4, 5);   // DRIVE -> TURN
    const auto hits = session.run(1000);
    ASSERT_EQ(hits.size(), 1u);
    const uint32_t turnTick = hits[0].tick;
    const std::vector<TraceRow> original = session.rows();

    // Rewind with the same code: the same rows come back, and running on reproduces the stop.
    ASSERT_TRUE(session.rewindTo(turnTick - 25));
    EXPECT_EQ(session.nextTick(), turnTick - 24);
    const auto again = session.run(1000);
    ASSERT_EQ(again.size(), 1u);
    EXPECT_EQ(again[0].tick, turnTick);
    std::string why;
    EXPECT_TRUE(ks::test::sameRows(original, session.rows(), &why)) << why;

    // Scrub back two seconds (25 ticks at 80 ms), change the side length, continue from there.
    std::ifstream in(fx.source);
    std::ostringstream text;
    text << in.rdbuf();
    std::string edited = text.str();
    edited.replace(edited.find("#define SIDE_LENGTH_MM 250"), 26, "#define SIDE_LENGTH_MM 400");
    const std::string editedPath = ks::test::writeSource("template_400.c", edited);
    std::string log;
    const std::string editedSo = ks::test::buildModule(editedPath, "-O1", &log);
    ASSERT_FALSE(editedSo.empty()) << log;
    ASSERT_TRUE(session.rewindTo(turnTick - 25, [&](TickSource &source) {
        static_cast<TemplateSource &>(source).switchTo(editedPath, editedSo);
    }));
    const auto later = session.run(1000);
    ASSERT_EQ(later.size(), 1u);
    EXPECT_NEAR(later[0].tick, turnTick + (400 - 250) / 8, 1.0)
        << "with 400 mm sides the turn comes 150 mm (about 19 ticks) later";
    const std::vector<TraceRow> past(original.begin(), original.begin() + turnTick - 24);
    const std::vector<TraceRow> replayed(session.rows().begin(), session.rows().begin() + turnTick - 24);
    EXPECT_TRUE(ks::test::sameRows(past, replayed, &why)) << "the past is unchanged: " << why;
    EXPECT_FALSE(session.rewindTo(session.nextTick())) << "cannot rewind to the future";
}
