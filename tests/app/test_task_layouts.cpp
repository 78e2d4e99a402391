// test_task_layouts.cpp - one dock layout per task (Edit, Run, Debug, Grade): what each shows, what
// the student changes is kept per task, Reset, the automatic switches, and each fits 1280x720.
#include "gui_test_support.h"

#include "gui/console_panel.h"
#include "gui/debug_controller.h"
#include "gui/main_window.h"
#include "gui/run_controller.h"
#include "gui/task_layouts.h"

#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QMenuBar>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QTest>

using namespace ks::app;
using ks::app::test::waitFor;
using Task = TaskLayouts::Task;

namespace {

QDockWidget *dock(MainWindow *w, const char *name)
{
    return w->findChild<QDockWidget *>(QLatin1String(name));
}

/** The dock is on screen (open, and the front tab of its group). */
bool onScreen(MainWindow *w, const char *name)
{
    QApplication::processEvents();
    QDockWidget *d = dock(w, name);
    return d && d->isVisible() && !d->visibleRegion().isEmpty();
}

/** Width of the editor / chart area as a share of the window's width. */
double editorShare(MainWindow *w)
{
    QApplication::processEvents();
    return double(w->centralWidget()->width()) / w->width();
}

} // namespace

TEST(TaskLayouts, EachTaskShowsWhatItNeedsAndKeepsWhatTheStudentChanged)
{
    QTemporaryDir dir;
    auto w = ks::app::test::makeTestWindow();
    w->resize(1280, 720);
    ASSERT_TRUE(w->newFromTemplate(dir.filePath("ws")));
    TaskLayouts *tasks = w->taskLayouts();
    ASSERT_NE(tasks, nullptr);
    QApplication::processEvents();
    EXPECT_EQ(tasks->current(), Task::Run) << "the first start is the Run layout (the robot and its Play button)";
    EXPECT_TRUE(onScreen(w.get(), "simulationDock"));
    const double runShare = editorShare(w.get());

    // Ctrl+1: Edit. The editor gets the width; the console stays below it.
    QTest::keyClick(w.get(), Qt::Key_1, Qt::ControlModifier);
    EXPECT_EQ(tasks->current(), Task::Edit) << "Ctrl+1 did not switch to the Edit layout";
    EXPECT_FALSE(onScreen(w.get(), "simulationDock")) << "the Edit layout still shows the simulation";
    EXPECT_FALSE(onScreen(w.get(), "sensorsDock"));
    EXPECT_FALSE(onScreen(w.get(), "testsDock")) << "the Tests panel (right of the editor) takes the Edit layout's width";
    EXPECT_TRUE(onScreen(w.get(), "consoleDock")) << "the Edit layout hides the console (build messages)";
    const double editShare = editorShare(w.get());
    std::printf("editor width at 1280x720: Run %.0f %%, Edit %.0f %%\n", 100 * runShare, 100 * editShare);
    EXPECT_GT(editShare, 0.95) << "the editor does not get the width in the Edit layout";
    EXPECT_LT(runShare, 0.6) << "the Run layout gives the editor the space the simulation needs";

    // The student closes the console in Edit; Run keeps its own docks, and Edit comes back as left.
    dock(w.get(), "consoleDock")->close();
    QTest::keyClick(w.get(), Qt::Key_2, Qt::ControlModifier);
    EXPECT_EQ(tasks->current(), Task::Run);
    EXPECT_TRUE(onScreen(w.get(), "simulationDock"));
    EXPECT_TRUE(onScreen(w.get(), "consoleDock")) << "closing the console in Edit closed it in Run too";
    QTest::keyClick(w.get(), Qt::Key_1, Qt::ControlModifier);
    EXPECT_FALSE(onScreen(w.get(), "consoleDock")) << "the Edit layout forgot that the student closed the console";

    // Reset puts this task (only) back to its preset.
    w->resetLayout();
    EXPECT_TRUE(onScreen(w.get(), "consoleDock")) << "Reset layout did not bring the console back";
    EXPECT_FALSE(onScreen(w.get(), "simulationDock")) << "Reset in Edit showed the Run layout's docks";

    // Debug and Grade bring their panels to the front.
    QTest::keyClick(w.get(), Qt::Key_3, Qt::ControlModifier);
    EXPECT_EQ(tasks->current(), Task::Debug);
    EXPECT_TRUE(onScreen(w.get(), "variablesDock")) << "the Debug layout does not show the variables";
    EXPECT_TRUE(onScreen(w.get(), "timelineDock")) << "the Debug layout does not show the timeline";
    EXPECT_TRUE(onScreen(w.get(), "breakpointsDock"));
    EXPECT_FALSE(onScreen(w.get(), "plotsDock"));
    QTest::keyClick(w.get(), Qt::Key_4, Qt::ControlModifier);
    EXPECT_EQ(tasks->current(), Task::Grade);
    EXPECT_TRUE(onScreen(w.get(), "requirementsDock")) << "the Grade layout does not show the requirement lamps";
    EXPECT_FALSE(onScreen(w.get(), "sensorsDock"));

    // The switcher in the menu bar's corner is the same four actions.
    QWidget *corner = w->menuBar()->cornerWidget(Qt::TopRightCorner);
    ASSERT_NE(corner, nullptr) << "no task switcher in the menu bar";
    EXPECT_TRUE(corner->isVisible());
    EXPECT_TRUE(tasks->action(Task::Grade)->isChecked());
    tasks->action(Task::Edit)->trigger();
    EXPECT_EQ(tasks->current(), Task::Edit);
    EXPECT_TRUE(tasks->action(Task::Edit)->isChecked());
    EXPECT_FALSE(tasks->action(Task::Grade)->isChecked());
}

TEST(TaskLayouts, LayoutsAreSavedAndRestoredWithTheSession)
{
    QTemporaryDir dir;
    {
        auto w = ks::app::test::makeTestWindow();
        ASSERT_TRUE(w->newFromTemplate(dir.filePath("ws")));
        QApplication::processEvents();
        w->taskLayouts()->switchTo(Task::Edit);
        dock(w.get(), "diagnosticsDock")->close();
        w->taskLayouts()->switchTo(Task::Debug);
        w->taskLayouts()->setAutomatic(false);
        w->taskLayouts()->save();
    }
    auto w = ks::app::test::makeTestWindow();
    QApplication::processEvents();
    ASSERT_TRUE(w->taskLayouts()->restore()) << "the saved layout of the current task was not restored";
    EXPECT_EQ(w->taskLayouts()->current(), Task::Debug);
    EXPECT_FALSE(w->taskLayouts()->automatic());
    EXPECT_TRUE(onScreen(w.get(), "variablesDock"));
    w->taskLayouts()->switchTo(Task::Edit);
    EXPECT_FALSE(dock(w.get(), "diagnosticsDock")->isVisible()) << "Edit's closed diagnostics came back after a restart";
    w->taskLayouts()->setAutomatic(true);
    w->taskLayouts()->save();
}

TEST(TaskLayouts, BuildAndRunShowsRunABreakpointStopShowsDebugAndEveryTaskFits1280x720)
{
    QTemporaryDir dir;
    auto w = ks::app::test::makeTestWindow();
    ASSERT_TRUE(w->newFromTemplate(dir.filePath("ws")));
    TaskLayouts *tasks = w->taskLayouts();
    QApplication::processEvents();

    // The chart in front while nothing runs gets the space (Edit).
    ASSERT_TRUE(w->newChartFromTemplate());
    QApplication::processEvents();
    EXPECT_EQ(tasks->current(), Task::Edit) << "the statechart tab came to the front but the layout stayed "
                                            << TaskLayouts::id(tasks->current()).toStdString();
    w->editorTabs()->setCurrentIndex(0);

    // With automatic switching off, F5 keeps the student's layout.
    tasks->setAutomatic(false);
    w->selectWorld(QStringLiteral("empty"));
    w->setSpeed(5.0);
    w->buildAndRun();
    ASSERT_TRUE(waitFor([&] { return w->runController()->phase() == RunController::Phase::Running; }, 60000))
        << w->consolePanel()->plainText().toStdString();
    EXPECT_EQ(tasks->current(), Task::Edit) << "F5 switched the layout although automatic switching is off";
    w->runController()->stop();
    ASSERT_TRUE(waitFor([&] { return w->runController()->phase() == RunController::Phase::Ended; }, 30000));

    tasks->setAutomatic(true);
    QString error;
    ASSERT_GT(w->debugController()->addCondition(QStringLiteral("netDistance > 50"), &error), 0);
    w->buildAndRun();
    EXPECT_EQ(tasks->current(), Task::Run) << "Build & Run did not show the Run layout";
    ASSERT_TRUE(waitFor([&] { return w->runController()->phase() == RunController::Phase::Running; }, 60000))
        << w->consolePanel()->plainText().toStdString();
    ASSERT_TRUE(waitFor([&] { return w->runController()->rows().size() > 5; }, 20000));
    EXPECT_TRUE(onScreen(w.get(), "simulationDock"));
    ks::app::test::clickPlay(w->simView());
    ASSERT_TRUE(waitFor([&] { return w->runController()->phase() == RunController::Phase::Paused; }, 30000))
        << "the run did not stop at the breakpoint";
    EXPECT_TRUE(waitFor([&] { return tasks->current() == Task::Debug; }, 10000))
        << "a breakpoint stop did not show the Debug layout";
    EXPECT_TRUE(onScreen(w.get(), "variablesDock"));

    // Every task's layout fits a 1280x720 laptop, while stopped at the breakpoint.
    for (Task task : {Task::Edit, Task::Run, Task::Debug, Task::Grade}) {
        tasks->switchTo(task);
        QApplication::processEvents();
        w->resize(1280, 720);
        QApplication::processEvents();
        const QSize min = w->minimumSizeHint().expandedTo(w->minimumSize());
        std::printf("task %s at 1280x720: size %dx%d, minimum %dx%d\n", TaskLayouts::id(task).toUtf8().constData(),
                    w->width(), w->height(), min.width(), min.height());
        EXPECT_LE(min.width(), 1280) << TaskLayouts::id(task).toStdString();
        EXPECT_LE(min.height(), 720) << TaskLayouts::id(task).toStdString();
        EXPECT_EQ(w->size(), QSize(1280, 720)) << TaskLayouts::id(task).toStdString();
    }
    w->runController()->stop();
}
