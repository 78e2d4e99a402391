// test_grade_view.cpp - the grade view: a double-click on a graded failure opens that scenario at
// its failing moment; the "Both odometry profiles" box lists what passes in one profile only.
#include "gui_test_support.h"
#include "../grading/fixture_copy.h"

#include "gui/debug_controller.h"
#include "gui/main_window.h"
#include "gui/requirements_panel.h"
#include "gui/run_controller.h"
#include "gui/sim_view.h"
#include "gui/timeline_widget.h"
#include "gui/world_document.h"

#include <gtest/gtest.h>

#include <QApplication>
#include <QCheckBox>
#include <QDir>
#include <QFile>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <QTreeWidget>

#include "ks/sim/grading/grade.h"
#include "ks/sim/grading/suite.h"

using namespace ks::app;
using ks::app::test::waitFor;

namespace {

/** A real double-click on a tree row (scrolled into view first). */
void doubleClick(QTreeWidget *tree, QTreeWidgetItem *item)
{
    tree->scrollToItem(item);
    const QPoint at = tree->visualItemRect(item).center();
    QTest::mouseClick(tree->viewport(), Qt::LeftButton, {}, at);
    QTest::mouseDClick(tree->viewport(), Qt::LeftButton, {}, at);
}

QTreeWidgetItem *lampItem(QTreeWidget *tree, const QString &id)
{
    for (int i = 0; i < tree->topLevelItemCount(); ++i)
        if (tree->topLevelItem(i)->text(0).startsWith(id + QLatin1Char(' ')))
            return tree->topLevelItem(i);
    return nullptr;
}

const RequirementLamp *lamp(const QList<RequirementLamp> &lamps, const QString &id)
{
    for (const auto &l : lamps)
        if (l.id == id)
            return &l;
    return nullptr;
}

/** Builds the open controller (F5), pauses it, then grades `scenario` with one seed. */
bool buildAndGrade(MainWindow &w, const QStringList &scenarios, bool clickGrade)
{
    RunController *run = w.runController();
    w.setSpeed(5.0);
    w.buildAndRun();
    if (!waitFor([&] { return run->phase() == RunController::Phase::Running; }, 90000)) {
        ADD_FAILURE() << "the controller did not build and start";
        return false;
    }
    w.togglePause();
    w.setGradeScope(scenarios, 1);
    QSignalSpy finished(&w, &MainWindow::gradeFinished);
    QPushButton *grade = w.requirementsPanel()->gradeButton();
    if (!waitFor([&] { return grade->isEnabled(); }, 20000)) {
        ADD_FAILURE() << "the Grade button stays disabled after a good build";
        return false;
    }
    if (clickGrade)
        QTest::mouseClick(grade, Qt::LeftButton);
    else
        w.startGrade();
    if (!waitFor([&] { return finished.count() == 1; }, 300000)) {
        ADD_FAILURE() << "grading never finished";
        return false;
    }
    return true;
}

/** Waits until the reproduction stopped at its failing moment; the row the timeline's cursor is on. */
int waitForStop(MainWindow &w)
{
    RunController *run = w.runController();
    const bool stopped = waitFor(
        [&] {
            return run->phase() == RunController::Phase::Paused && !w.debugController()->stopAtTimePending() &&
                   w.timelinePanel()->timeline()->cursorRow() >= 0;
        },
        180000);
    if (!stopped) {
        ADD_FAILURE() << "the reproduced run did not stop at the failing moment (phase "
                      << int(run->phase()) << ", " << run->rows().size() << " rows)";
        return -1;
    }
    return w.timelinePanel()->timeline()->cursorRow();
}

/** What the user sees after the double-click: the failing run's world, time, state and message. */
void expectShowsFailure(MainWindow &w, const GradedRun &failure, int cursor)
{
    RunController *run = w.runController();
    const auto &rows = run->rows();
    ASSERT_GE(cursor, 0);
    ASSERT_LT(size_t(cursor), rows.size());
    const double period = ks::sim::controlPeriod(run->runSpec().config.profile);
    EXPECT_LE(std::abs(rows[size_t(cursor)].t_s - failure.at_s), period + 1e-6)
        << "the timeline stops at t = " << rows[size_t(cursor)].t_s << " s, the failure is at " << failure.at_s << " s";
    // The state shown is the one of that moment (the view's row and the cursor's are the same).
    EXPECT_DOUBLE_EQ(w.simView()->row().t_s, rows[size_t(cursor)].t_s) << "the world view shows another moment";
    EXPECT_DOUBLE_EQ(w.simView()->row().pose.x_m, rows[size_t(cursor)].pose.x_m);
    // The world, the seed and the profile are the failing run's.
    ks::sim::Diagnostics diagnostics;
    auto suite = ks::sim::resolveSuite("navigation", diagnostics);
    ASSERT_TRUE(suite);
    auto expected = ks::sim::scenarioRun(*suite, failure.scenario.toStdString(), failure.seed, diagnostics);
    ASSERT_TRUE(expected) << failure.scenario.toStdString();
    const auto &world = w.worldDocument()->world();
    EXPECT_NEAR(world.start.x_m, expected->world.start.x_m, 1e-9) << "the world is not the scenario's (start x)";
    EXPECT_NEAR(world.start.y_m, expected->world.start.y_m, 1e-9) << "the world is not the scenario's (start y)";
    EXPECT_EQ(world.obstacles.size(), expected->world.obstacles.size()) << "the world is not the scenario's";
    EXPECT_EQ(run->runSpec().config.seed, failure.seed);
    EXPECT_EQ(QString::fromLatin1(run->runSpec().config.profile == KS_PROFILE_CYBERSIM ? "cybersim" : "robot"),
              failure.profile);
    EXPECT_NEAR(rows.front().pose.x_m, expected->world.start.x_m, 0.02) << "the run did not start at the graded start";
    EXPECT_NEAR(rows.front().pose.y_m, expected->world.start.y_m, 0.02) << "the run did not start at the graded start";
    // The failing requirement's message: in the status bar and in the panel.
    const QString status = w.statusBar()->currentMessage();
    EXPECT_TRUE(status.contains(failure.requirement + QStringLiteral(" failed at t = ")))
        << "status bar: " << status.toStdString();
    EXPECT_TRUE(status.contains(failure.message)) << "status bar: " << status.toStdString();
    const QString notice = w.requirementsPanel()->notice();
    EXPECT_TRUE(notice.contains(failure.message)) << "panel: " << notice.toStdString();
    EXPECT_TRUE(notice.contains(QStringLiteral("--scenario ") + failure.scenario)) << notice.toStdString();
}

} // namespace

TEST(GradeView, DoubleClickOnAFailedRequirementOpensTheScenarioAtItsFailingMoment)
{
    QTemporaryDir dir;
    auto w = ks::app::test::makeTestWindow();
    ASSERT_TRUE(w->newFromTemplate(dir.filePath("ws")));
    ASSERT_TRUE(buildAndGrade(*w, {QStringLiteral("obstacle-front")}, false));

    RequirementsPanel *panel = w->requirementsPanel();
    const RequirementLamp *failed = lamp(panel->lamps(), QStringLiteral("R2c-v"));
    ASSERT_NE(failed, nullptr);
    ASSERT_EQ(failed->status, RequirementLamp::Status::Failed) << failed->message.toStdString();
    ASSERT_FALSE(failed->failures.isEmpty()) << "a graded failure must name its run";
    const GradedRun failure = failed->failures.front();
    EXPECT_EQ(failure.scenario, QStringLiteral("obstacle-front"));
    EXPECT_GT(failure.at_s, 0.0);

    // Start somewhere else, so loading the scenario's world is seen.
    ASSERT_TRUE(w->selectWorld(QStringLiteral("empty")));
    QTreeWidgetItem *item = lampItem(panel->lampTree(), QStringLiteral("R2c-v"));
    ASSERT_NE(item, nullptr) << "no row for R2c-v in the lamp tree";
    doubleClick(panel->lampTree(), item);
    expectShowsFailure(*w, failure, waitForStop(*w));
    // The graded lamps stay while the failure is shown (the live monitors do not replace them).
    const RequirementLamp *still = lamp(panel->lamps(), QStringLiteral("R2c-v"));
    ASSERT_NE(still, nullptr);
    EXPECT_FALSE(still->failures.isEmpty()) << "the graded report was replaced by live lamps";

    // The failing run's own row (a child of the lamp) opens it as well.
    item = lampItem(panel->lampTree(), QStringLiteral("R2c-v"));
    ASSERT_NE(item, nullptr);
    ASSERT_GE(item->childCount(), 1) << "the failed lamp lists no failing runs";
    item->setExpanded(true);
    ASSERT_TRUE(w->selectWorld(QStringLiteral("empty")));
    doubleClick(panel->lampTree(), item->child(0));
    expectShowsFailure(*w, failure, waitForStop(*w));
}

TEST(GradeView, BothProfilesBoxListsWhatFailsInOneProfileOnlyAndIsRemembered)
{
    QTemporaryDir dir;
    // A self-contained copy: the student build refuses includes that leave the folder (docs/sandbox.md).
    ks::test::makeSelfContainedFixture(KS_TEST_SOURCE_DIR "/tests/fixtures/controllers/grading", "signed-distance",
                                       dir.filePath("ws").toStdString());
    const QString controller = dir.filePath("ws/kobukiNavigationStatechart.c");
    {
        auto w = ks::app::test::makeTestWindow();
        ASSERT_TRUE(w->openController(controller));
        RequirementsPanel *panel = w->requirementsPanel();
        panel->setBothProfiles(false);
        QCheckBox *box = panel->bothProfilesBox();
        QTest::mouseClick(box, Qt::LeftButton, {}, QPoint(8, box->height() / 2));
        ASSERT_TRUE(box->isChecked()) << "clicking the check box did not check it";
        ASSERT_TRUE(buildAndGrade(*w, {QStringLiteral("obstacle-front")}, true));

        const QList<ProfileDifferenceRow> rows = panel->profileDifferences();
        const ProfileDifferenceRow *r4e = nullptr;
        for (const auto &row : rows)
            if (row.failing.requirement == QLatin1String("R4e"))
                r4e = &row;
        ASSERT_NE(r4e, nullptr) << "R4e (backs up forever on the robot) is not listed as a profile difference";
        EXPECT_EQ(r4e->failing.profile, QStringLiteral("robot"));
        EXPECT_EQ(r4e->passesIn, QStringLiteral("cybersim"));
        EXPECT_GT(r4e->divergedAt_s, 0.0) << "no first divergence moment";
        EXPECT_LE(r4e->divergedAt_s, r4e->failing.at_s) << "the runs diverge after the failure";
        EXPECT_TRUE(r4e->cause.contains(QStringLiteral("reference_logic.h:"))) << r4e->cause.toStdString();
        EXPECT_TRUE(r4e->cause.contains(QStringLiteral("netDistance"))) << r4e->cause.toStdString();
        // Shown in the panel, one row per difference, with the cause in the row's text.
        QTreeWidget *tree = panel->differenceTree();
        ASSERT_TRUE(tree->isVisible()) << "the difference list is hidden";
        ASSERT_EQ(tree->topLevelItemCount(), rows.size());
        QTreeWidgetItem *row = nullptr;
        for (int i = 0; i < tree->topLevelItemCount(); ++i)
            if (tree->topLevelItem(i)->text(0).startsWith(QStringLiteral("R4e")))
                row = tree->topLevelItem(i);
        ASSERT_NE(row, nullptr);
        EXPECT_TRUE(row->text(1).contains(QStringLiteral("first diverge at"))) << row->text(1).toStdString();
        EXPECT_TRUE(row->toolTip(1).contains(QStringLiteral("reference_logic.h:"))) << row->toolTip(1).toStdString();

        // A double-click on the difference opens the robot run at its failing moment.
        doubleClick(tree, row);
        expectShowsFailure(*w, r4e->failing, waitForStop(*w));
    }
    // The setting is remembered by the next window.
    auto again = ks::app::test::makeTestWindow();
    EXPECT_TRUE(again->requirementsPanel()->bothProfiles()) << "the check box forgot its setting";
    again->requirementsPanel()->setBothProfiles(false);
    EXPECT_FALSE(QSettings().value(QStringLiteral("grade/bothProfiles")).toBool());
}

// #17 item 5: grading while the live run goes on. The live monitors must not turn the graded lamps
// back to grey (pending) as soon as the next rows arrive.
TEST(GradeView, AGradeDuringALiveRunKeepsItsLampsWhileTheRunGoesOn)
{
    QTemporaryDir dir;
    auto w = ks::app::test::makeTestWindow();
    ASSERT_TRUE(w->newFromTemplate(dir.filePath("ws")));
    RunController *run = w->runController();
    w->setSpeed(1.0);
    w->buildAndRun();
    ASSERT_TRUE(waitFor([&] { return run->phase() == RunController::Phase::Running; }, 90000));
    ks::app::test::clickPlay(w->simView());   // the robot drives: the live lamps change as it goes
    w->setGradeScope({QStringLiteral("obstacle-front")}, 1);
    QSignalSpy finished(w.get(), &MainWindow::gradeFinished);
    ASSERT_TRUE(waitFor([&] { return w->requirementsPanel()->gradeButton()->isEnabled(); }, 20000));
    w->startGrade();
    ASSERT_TRUE(waitFor([&] { return finished.count() == 1; }, 300000)) << "grading never finished";
    ASSERT_EQ(run->phase(), RunController::Phase::Running) << "the live run did not go on during the grade";

    const QList<RequirementLamp> graded = w->requirementsPanel()->lamps();
    const RequirementLamp *failed = lamp(graded, QStringLiteral("R2c-v"));
    ASSERT_NE(failed, nullptr);
    ASSERT_EQ(failed->status, RequirementLamp::Status::Failed) << "the graded report is not shown";
    const size_t rowsAtGrade = run->rows().size();
    ASSERT_TRUE(waitFor([&] { return run->rows().size() > rowsAtGrade + 25; }, 60000))
        << "the live run stopped adding rows after the grade";
    QApplication::processEvents();
    EXPECT_EQ(w->requirementsPanel()->lamps(), graded)
        << "the live run replaced the graded lamps " << run->rows().size() - rowsAtGrade << " rows after the grade";
    run->stop();
}
