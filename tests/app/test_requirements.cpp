// test_requirements.cpp - live requirement lamps during a run, and the Grade button's report.
#include "gui_test_support.h"

#include "gui/main_window.h"
#include "gui/requirements_panel.h"
#include "gui/run_controller.h"
#include "gui/sim_view.h"
#include "gui/world_document.h"

#include <gtest/gtest.h>

#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

using namespace ks::app;
using ks::app::test::waitFor;

namespace {

const RequirementLamp *lamp(const QList<RequirementLamp> &lamps, const QString &id)
{
    for (const auto &l : lamps)
        if (l.id == id)
            return &l;
    return nullptr;
}

struct LampFixture {
    LampFixture()
    {
        window = ks::app::test::makeTestWindow();
        EXPECT_TRUE(window->newFromTemplate(dir.filePath("ws")));
    }
    QTemporaryDir dir;
    std::unique_ptr<MainWindow> window;
};

} // namespace

TEST(Requirements, LampsFollowTheRunAndTheGradeButtonReportsTheSuite)
{
    LampFixture f;
    RunController *run = f.window->runController();
    f.window->setSpeed(5.0);
    f.window->buildAndRun();
    ASSERT_TRUE(waitFor([&] { return run->phase() == RunController::Phase::Running; }, 60000))
        << "the template did not build and start";
    ASSERT_TRUE(waitFor([&] { return run->rows().size() > 20; }, 20000)) << "the simulation does not advance";

    RequirementsPanel *panel = f.window->requirementsPanel();
    const auto lamps = panel->lamps();
    ASSERT_FALSE(lamps.isEmpty()) << "no requirement lamps are shown during a run";
    const RequirementLamp *r1 = lamp(lamps, "R1");
    ASSERT_NE(r1, nullptr) << "the startup requirement R1 has no lamp";
    EXPECT_NE(r1->status, RequirementLamp::Status::Failed)
        << "R1 failed although the template waits for Play: " << r1->message.toStdString();
    const RequirementLamp *r4c = lamp(lamps, "R4c");
    ASSERT_NE(r4c, nullptr) << "abnormal termination (R4c) has no lamp";

    // Grade: the template passes startup and fails avoidance, as the course's template does.
    QSignalSpy finished(f.window.get(), &MainWindow::gradeFinished);
    f.window->togglePause();
    f.window->startGrade();
    ASSERT_TRUE(waitFor([&] { return finished.count() == 1; }, 180000)) << "grading never finished";
    const double score = finished.at(0).at(0).toDouble();
    const double maxScore = finished.at(0).at(1).toDouble();
    EXPECT_GT(maxScore, 0.0);
    EXPECT_GT(score, 0.0) << "the template earned nothing, yet it passes startup and pause/resume";
    EXPECT_LT(score, maxScore) << "the template got full marks, yet it does not avoid obstacles";
    const auto graded = panel->lamps();
    const RequirementLamp *objects = lamp(graded, "R2c-iii");
    ASSERT_NE(objects, nullptr) << "the graded lamps lack object avoidance (R2c-iii)";
    EXPECT_EQ(objects->status, RequirementLamp::Status::Failed)
        << "the template does not avoid objects, but the graded lamp says " << objects->message.toStdString();
    EXPECT_GE(objects->at_s, 0.0) << "a failed lamp must carry the failing moment";
    const RequirementLamp *startup = lamp(graded, "R1");
    ASSERT_NE(startup, nullptr);
    EXPECT_EQ(startup->status, RequirementLamp::Status::Passed) << startup->message.toStdString();
}
