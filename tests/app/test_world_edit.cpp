// test_world_edit.cpp - the world editor driven by mouse input on the simulation view, with undo/redo.
#include "gui_test_support.h"

#include "gui/main_window.h"
#include "gui/sim_view.h"
#include "gui/world_document.h"
#include "gui/world_edit_tool.h"

#include <gtest/gtest.h>

#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>

#include <cmath>

using namespace ks::app;

namespace {

ks::sim::WorldDef squareRoom()
{
    ks::sim::WorldDef w;
    w.name = "test-room";
    w.title = "Test room";
    w.floors.push_back({{0, 0}, {4, 0}, {4, 4}, {0, 4}});
    w.start = {1.0, 1.0, 0.0};
    return w;
}

struct Fixture {
    Fixture()
    {
        ks::app::test::ensureApp();
        MainWindowOptions o;
        o.restoreSession = false;
        window = std::make_unique<MainWindow>(o);
        window->worldDocument()->load(squareRoom());
        window->show();
        window->simView()->fitWorld();
        window->setWorldEditMode(true);
        QTest::qWait(20);
    }
    QPoint at(double x, double y) const { return window->simView()->worldToScreen({x, y}).toPoint(); }
    const ks::sim::WorldDef &world() const { return window->worldDocument()->world(); }
    std::unique_ptr<MainWindow> window;
};

} // namespace

TEST(WorldEditor, AddMoveUndoRedoAnObstacleWithTheMouse)
{
    Fixture f;
    SimView *view = f.window->simView();
    f.window->worldEditTool()->setMode(WorldEditTool::Mode::AddBox);
    QTest::mouseClick(view, Qt::LeftButton, {}, f.at(2.5, 2.5));
    ASSERT_EQ(f.world().obstacles.size(), 1u) << "clicking with the box tool did not add an obstacle";
    const auto placed = f.world().obstacles[0].center;
    EXPECT_NEAR(placed.x, 2.5, 0.05) << "the box is not where the user clicked";
    EXPECT_NEAR(placed.y, 2.5, 0.05);

    // Drag it 1 m to the left in several mouse moves: one undo step.
    QTest::mousePress(view, Qt::LeftButton, {}, f.at(2.5, 2.5));
    for (int i = 1; i <= 5; ++i)
        QTest::mouseMove(view, f.at(2.5 - 0.2 * i, 2.5));
    QTest::mouseRelease(view, Qt::LeftButton, {}, f.at(1.5, 2.5));
    EXPECT_NEAR(f.world().obstacles[0].center.x, 1.5, 0.05) << "dragging did not move the obstacle";
    QUndoStack *undo = f.window->worldDocument()->undoStack();
    EXPECT_EQ(undo->count(), 2) << "a drag must be a single undo step (add + move = 2)";

    undo->undo();
    ASSERT_EQ(f.world().obstacles.size(), 1u);
    EXPECT_NEAR(f.world().obstacles[0].center.x, 2.5, 0.05) << "undo did not move the obstacle back";
    undo->undo();
    EXPECT_TRUE(f.world().obstacles.empty()) << "undo did not remove the added obstacle";
    undo->redo();
    undo->redo();
    ASSERT_EQ(f.world().obstacles.size(), 1u) << "redo did not restore the obstacle";
    EXPECT_NEAR(f.world().obstacles[0].center.x, 1.5, 0.05) << "redo did not restore the move";

    // Delete with the keyboard, then undo the deletion.
    f.window->worldEditTool()->select(WorldEditTool::Kind::Obstacle, 0);
    QTest::keyClick(view, Qt::Key_Delete);
    EXPECT_TRUE(f.world().obstacles.empty()) << "Delete did not remove the selected obstacle";
    undo->undo();
    EXPECT_EQ(f.world().obstacles.size(), 1u) << "undo did not bring the deleted obstacle back";
}

TEST(WorldEditor, DraggingTheStartPoseMovesAndTurnsIt)
{
    Fixture f;
    SimView *view = f.window->simView();
    QTest::mousePress(view, Qt::LeftButton, {}, f.at(1.0, 1.0));
    QTest::mouseMove(view, f.at(1.5, 1.2));
    QTest::mouseMove(view, f.at(2.0, 1.5));
    QTest::mouseRelease(view, Qt::LeftButton, {}, f.at(2.0, 1.5));
    EXPECT_NEAR(f.world().start.x_m, 2.0, 0.05) << "dragging the robot did not move the start pose";
    EXPECT_NEAR(f.world().start.y_m, 1.5, 0.05);
    // The heading handle sits ahead of the robot; drag it to point the robot up (+y).
    const double r = f.world().robot.bodyRadius_m + 0.12;
    QTest::mousePress(view, Qt::LeftButton, {}, f.at(2.0 + r, 1.5));
    QTest::mouseMove(view, f.at(2.0, 2.5));
    QTest::mouseRelease(view, Qt::LeftButton, {}, f.at(2.0, 2.5));
    EXPECT_NEAR(f.world().start.yaw_rad, M_PI / 2, 0.1) << "dragging the heading handle did not turn the start pose";
    f.window->worldDocument()->undoStack()->undo();
    EXPECT_NEAR(f.world().start.yaw_rad, 0.0, 1e-9) << "undo did not restore the heading";
}

TEST(WorldEditor, DrawsHolesAndRampsAndSavesAWorldFileThatLoadsBack)
{
    Fixture f;
    SimView *view = f.window->simView();
    f.window->worldEditTool()->setMode(WorldEditTool::Mode::DrawHole);
    QTest::mouseClick(view, Qt::LeftButton, {}, f.at(3.0, 3.0));
    QTest::mouseClick(view, Qt::LeftButton, {}, f.at(3.5, 3.0));
    QTest::mouseClick(view, Qt::LeftButton, {}, f.at(3.5, 3.5));
    QTest::keyClick(view, Qt::Key_Return);
    ASSERT_EQ(f.world().holes.size(), 1u) << "drawing three corners and Enter did not add a hole";
    EXPECT_EQ(f.world().holes[0].outline.size(), 3u);
    f.window->worldEditTool()->setMode(WorldEditTool::Mode::DrawRamp);
    for (auto [x, y] : {std::pair{0.5, 2.5}, {1.5, 2.5}, {1.5, 3.5}, {0.5, 3.5}})
        QTest::mouseClick(view, Qt::LeftButton, {}, f.at(x, y));
    QTest::mouseDClick(view, Qt::LeftButton, {}, f.at(0.5, 3.5));
    ASSERT_EQ(f.world().ramps.size(), 1u) << "drawing a ramp outline did not add a ramp";
    EXPECT_EQ(f.world().ramps[0].outline.size(), 4u) << "the double-click added a duplicate corner";
    EXPECT_GT(f.world().ramps[0].slope_deg, 0.0) << "a new ramp should be sloped";

    QTemporaryDir dir;
    const QString path = dir.filePath("edited.json");
    ASSERT_TRUE(f.window->saveWorldAs(path));
    ks::sim::Diagnostics diagnostics;
    auto loaded = ks::sim::loadWorld(path.toStdString(), diagnostics);
    ASSERT_TRUE(loaded.has_value()) << "the saved world does not load: "
                                    << (diagnostics.empty() ? "" : diagnostics[0].format());
    EXPECT_EQ(loaded->holes.size(), 1u) << "the saved world lost the hole";
    EXPECT_EQ(loaded->ramps.size(), 1u) << "the saved world lost the ramp";
    EXPECT_FALSE(f.window->worldDocument()->isModified()) << "saving should mark the world as unmodified";
}
