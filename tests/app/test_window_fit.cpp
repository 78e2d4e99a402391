// test_window_fit.cpp - the IDE fits a 1280x720 laptop screen in every state; the find bar is usable.
#include "gui_test_support.h"

#include "code/code_editor.h"
#include "code/find_bar.h"
#include "gui/console_panel.h"
#include "gui/debug_controller.h"
#include "gui/main_window.h"
#include "gui/run_controller.h"
#include "gui/window_fit.h"

#include <gtest/gtest.h>

#include <QApplication>
#include <QDockWidget>
#include <QLineEdit>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

using namespace ks::app;
using ks::app::test::waitFor;

namespace {

const QSize kLaptop(1280, 720);

/** The window at 1280x720 in `state`: its minimum size and its size after resize() fit the screen. */
void expectFits(MainWindow *w, const char *state)
{
    QApplication::processEvents();
    w->resize(kLaptop);
    QApplication::processEvents();
    const QSize min = w->minimumSizeHint().expandedTo(w->minimumSize());
    std::printf("window fit [%s]: size %dx%d, minimum %dx%d\n", state, w->width(), w->height(), min.width(),
                min.height());
    EXPECT_LE(min.width(), kLaptop.width()) << state << ": a dock raises the minimum width to " << min.width();
    EXPECT_LE(min.height(), kLaptop.height()) << state << ": a dock raises the minimum height to " << min.height();
    EXPECT_EQ(w->size(), kLaptop) << state << ": the window cannot be made 1280x720, it is " << w->width() << "x"
                                  << w->height();
}

} // namespace

TEST(WindowFit, FirstStartSizeAndRestoredGeometryFitTheScreen)
{
    EXPECT_EQ(initialWindowSize({1920, 1050}), QSize(1440, 900)) << "a large screen gets the preferred size";
    EXPECT_EQ(initialWindowSize({1280, 690}), QSize(1280, 690)) << "a laptop screen gets its available area";
    const QRect screen(0, 0, 1280, 690);
    const QRect clamped = clampToScreen(QRect(300, 200, 1440, 964), screen);
    EXPECT_TRUE(screen.contains(clamped)) << "a restored 1440x964 geometry was not pulled onto a 1280x690 screen";
    EXPECT_EQ(clamped.size(), QSize(1280, 690));
    EXPECT_EQ(clampToScreen(QRect(10, 10, 800, 600), screen), QRect(10, 10, 800, 600)) << "a fitting geometry moved";
}

TEST(WindowFit, EveryStateFits1280x720)
{
    QTemporaryDir dir;
    auto w = ks::app::test::makeTestWindow();
    ASSERT_TRUE(w->newFromTemplate(dir.filePath("ws")));
    expectFits(w.get(), "C file");

    ASSERT_TRUE(w->newChartFromTemplate());
    expectFits(w.get(), "chart open");
    w->editorTabs()->setCurrentIndex(0);

    // Debugging: stopped at a breakpoint, the timeline scrubbed back (its cursor text is long).
    QString error;
    ASSERT_GT(w->debugController()->addCondition(QStringLiteral("netDistance > 50"), &error), 0);
    w->selectWorld(QStringLiteral("empty"));
    w->setSpeed(5.0);
    w->buildAndRun();
    ASSERT_TRUE(waitFor([&] { return w->runController()->phase() == RunController::Phase::Running; }, 60000))
        << w->consolePanel()->plainText().toStdString();
    ASSERT_TRUE(waitFor([&] { return w->runController()->rows().size() > 5; }, 20000));
    ks::app::test::clickPlay(w->simView());
    ASSERT_TRUE(waitFor([&] { return w->runController()->phase() == RunController::Phase::Paused; }, 30000))
        << "the run did not stop at the breakpoint";
    for (QDockWidget *d : w->findChildren<QDockWidget *>())
        if (d->objectName() == QLatin1String("timelineDock") || d->objectName() == QLatin1String("whyNotDock")) {
            d->show();
            d->raise();
        }
    w->scrubTo(int(w->runController()->rows().size() / 2));
    expectFits(w.get(), "debugging, timeline scrubbed");

    for (QDockWidget *d : w->findChildren<QDockWidget *>())
        if (d->objectName() == QLatin1String("deployDock")) {
            d->show();
            d->raise();
        }
    expectFits(w.get(), "deploy dock shown");
}

TEST(WindowFit, TheFindFieldIsWideAndEscClosesTheBar)
{
    auto w = ks::app::test::makeTestWindow();
    w->resize(kLaptop);
    w->findBar()->activate(false);
    QApplication::processEvents();
    ASSERT_TRUE(w->findBar()->isVisible());
    EXPECT_GE(w->findBar()->findField()->width(), 150) << "the find field is only "
                                                       << w->findBar()->findField()->width() << " px wide";
    QTest::keyClick(w->findBar()->findField(), Qt::Key_Escape);
    EXPECT_FALSE(w->findBar()->isVisible()) << "Esc did not close the find bar";
}

TEST(WindowFit, TestsPanelWithResultsFits1280x720)
{
    QTemporaryDir dir;
    auto w = ks::app::test::makeTestWindow();
    ASSERT_TRUE(w->newFromTemplate(dir.filePath("ws")));
    auto *dock = w->findChild<QDockWidget *>(QStringLiteral("testsDock"));
    ASSERT_NE(dock, nullptr);
    dock->show();
    dock->raise();
    QSignalSpy finished(w.get(), &MainWindow::testsFinished);
    w->runTests();   // the bundled template scenarios: long result texts in every row
    ASSERT_TRUE(waitFor([&] { return finished.count() == 1; }, 240000));
    expectFits(w.get(), "tests dock with results");
}
