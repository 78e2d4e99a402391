// test_chart_tab.cpp - a statechart in the tab beside the code editor: open it, Build & Run, Play.
#include "gui_test_support.h"

#include "chart_editor.h"
#include "gui/main_window.h"
#include "gui/run_controller.h"
#include "gui/sim_view.h"
#include "gui/workspace.h"

#include <gtest/gtest.h>

#include <QDir>
#include <QFileInfo>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>

using namespace ks::app;
using ks::app::test::readText;
using ks::app::test::waitFor;

TEST(ChartTab, TheTemplateChartRunsFromItsTabAndWaitsForPlay)
{
    QTemporaryDir dir;
    const auto owner = ks::app::test::makeTestWindow();
    MainWindow &window = *owner;
    ASSERT_TRUE(window.newFromTemplate(dir.filePath("ws")));
    const QString handWritten = readText(window.workspace()->controllerPath());

    ASSERT_TRUE(window.newChartFromTemplate()) << "the template chart could not be opened";
    ASSERT_NE(window.chartEditor(), nullptr);
    EXPECT_EQ(window.editorTabs()->currentWidget(), static_cast<QWidget *>(window.chartEditor()))
        << "opening a chart did not show the Statechart tab";
    EXPECT_EQ(window.editorTabs()->count(), 2) << "the chart tab should sit beside the code editor";

    RunController *run = window.runController();
    window.setSpeed(5.0);
    window.buildAndRun();
    ASSERT_TRUE(waitFor([&] { return run->phase() == RunController::Phase::Running; }, 60000))
        << "the chart's generated C did not build and start";
    const QString generated = QDir(window.workspace()->folder()).filePath("generated/kobukiNavigationStatechart.c");
    EXPECT_TRUE(QFileInfo::exists(generated)) << "no generated C beside the chart";
    EXPECT_EQ(readText(window.workspace()->controllerPath()), handWritten)
        << "running the chart changed the hand-written controller";
    ASSERT_TRUE(waitFor([&] { return run->rows().size() > 20; }, 20000)) << "the simulation does not advance";
    const auto start = run->rows().front().pose;
    auto moved = [&] {
        const auto &p = run->rows().back().pose;
        return std::hypot(p.x_m - start.x_m, p.y_m - start.y_m);
    };
    EXPECT_LT(moved(), 0.005) << "the chart's controller moved before Play";
    EXPECT_GE(run->rows().back().state, 0) << "the state of the generated controller is not known";

    ks::app::test::clickPlay(window.simView());
    EXPECT_TRUE(waitFor([&] { return moved() > 0.10; }, 20000))
        << "the chart's controller did not drive after Play (moved " << moved() << " m)";
}
