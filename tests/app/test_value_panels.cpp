// test_value_panels.cpp - Sensors and Variables as a student reads them: values not cut at the dock's
// width at 1280x720, the full text in the tooltip when the dock is narrow, structs expandable.
#include <gtest/gtest.h>

#include <QApplication>
#include <cstdio>
#include <QFontMetrics>
#include <QHeaderView>
#include <QTreeWidgetItemIterator>

#include "gui/debug_panel.h"
#include "gui/sensor_panel.h"
#include "gui_test_support.h"

namespace ks::app {
namespace {

/** Leaf values whose text is wider than the value column (as a bold changed value). */
QStringList cutValues(QTreeWidget &tree)
{
    QFont bold = tree.font();
    bold.setBold(true);
    const QFontMetrics fm(bold);
    QStringList cut;
    for (QTreeWidgetItemIterator it(&tree); *it; ++it) {
        const QTreeWidgetItem *item = *it;
        if (item->isFirstColumnSpanned() || item->childCount() > 0)
            continue;
        if (fm.horizontalAdvance(item->text(1)) + 6 > tree.header()->sectionSize(1))
            cut << item->text(0) + QStringLiteral(" = ") + item->text(1);
    }
    return cut;
}

ks::sim::TraceRow drivingRow()
{
    ks::sim::TraceRow r;
    r.t_s = 123.45;
    r.tick = 1543;
    r.netDistance = -12345;
    r.netAngle = -179;
    r.leftCmd_mm_s = -110;
    r.rightCmd_mm_s = -110;
    r.baseSpeed_mm_s = -110;
    r.baseRadius_mm = -1;
    r.state = 4;
    r.sensors.BatteryVoltage = 161;
    r.sensors.Angle = -17999;
    return r;
}

// At 1280x720 the Sensors dock is about 320 px wide: every value is readable in full.
TEST(SensorPanel, ValuesAreNotCutAtTheDockWidthOf1280x720)
{
    test::ensureApp();
    SensorPanel panel;
    panel.setStateNames({"INITIAL", "PAUSE", "UNPAUSE", "UNPAUSE_RELEASE", "DRIVE", "TURN"});
    panel.resize(320, 500);
    panel.show();
    panel.setRow(drivingRow());
    QApplication::processEvents();
    EXPECT_EQ(cutValues(panel), QStringList()) << "values cut at 320 px";
    std::printf("[sensors] viewport %d, name column %d, value column %d\n", panel.viewport()->width(),
                panel.header()->sectionSize(0), panel.header()->sectionSize(1));
    EXPECT_EQ(panel.value("base speed"), QString("-110 mm/s"));
    EXPECT_EQ(panel.value("base radius"), QString("-1 mm"));
    // The controller's names have room too; a long wheel-field name may be elided, with its C path
    // in the tooltip.
    const QFontMetrics fm(panel.font());
    for (QTreeWidgetItemIterator it(&panel); *it; ++it) {
        const QTreeWidgetItem *item = *it;
        if (item->isFirstColumnSpanned())
            continue;
        const bool cut = fm.horizontalAdvance(item->text(0)) + 2 * panel.indentation() + 4 > panel.header()->sectionSize(0);
        if (item->parent() == panel.topLevelItem(0)) {
            EXPECT_FALSE(cut) << item->text(0).toStdString() << " is cut at 320 px";
        }
        EXPECT_TRUE(item->toolTip(0).endsWith(item->text(0))) << item->text(0).toStdString();
    }
}

TEST(SensorPanel, ANarrowDockElidesAndTheTooltipHasTheFullValue)
{
    test::ensureApp();
    SensorPanel panel;
    panel.resize(170, 400);
    panel.show();
    panel.setRow(drivingRow());
    QApplication::processEvents();
    const QStringList cut = cutValues(panel);
    ASSERT_FALSE(cut.isEmpty()) << "control: at 170 px something must be cut";
    for (QTreeWidgetItemIterator it(&panel); *it; ++it) {
        if (!(*it)->isFirstColumnSpanned() && (*it)->childCount() == 0) {
            EXPECT_EQ((*it)->toolTip(1), (*it)->text(1)) << (*it)->text(0).toStdString();
        }
    }
    // The values keep their room first: the names give way (down to half the width).
    EXPECT_LE(panel.header()->sectionSize(0), 170 * 3 / 5);
}

TEST(VariablesPanel, StructsExpandIntoTheirFieldsAndKeepTheirStateAcrossTicks)
{
    test::ensureApp();
    VariablesPanel panel;
    panel.resize(320, 400);
    panel.show();
    const QString sensors = QStringLiteral(
        "{TimeStamp = 12, bumps_wheelDrops = {bumpLeft = 1 '\\001', bumpRight = 0 '\\000'}, name = \"a, {b}\", "
        "cliff = {3, 4}}");
    panel.setValues({{"stopped at", "ctl.c:52"}, {"sensors", sensors}, {"accelAxes.x", "0.012"}, {"accelAxes.y", "-0.98"}});
    // gdb's struct text becomes fields, nested structs and arrays included.
    EXPECT_EQ(panel.value("sensors.TimeStamp"), QString("12"));
    EXPECT_EQ(panel.value("sensors.bumps_wheelDrops.bumpLeft"), QString("1 '\\001'"));
    EXPECT_EQ(panel.value("sensors.name"), QString("\"a, {b}\"")) << "a comma or brace inside a string split the value";
    EXPECT_EQ(panel.value("sensors.cliff.[1]"), QString("4"));
    const auto found = panel.findItems("sensors", Qt::MatchExactly | Qt::MatchRecursive);
    ASSERT_EQ(found.size(), 1);
    QTreeWidgetItem *item = found.first();
    EXPECT_EQ(item->childCount(), 4);
    EXPECT_EQ(item->toolTip(1), sensors) << "the whole struct text is in the tooltip";
    // Dotted row fields hang under their struct.
    const auto accel = panel.findItems("accelAxes", Qt::MatchExactly | Qt::MatchRecursive);
    ASSERT_EQ(accel.size(), 1);
    EXPECT_EQ(accel.first()->childCount(), 2);
    EXPECT_EQ(accel.first()->text(1), QString("{2 fields}"));
    EXPECT_EQ(panel.value("accelAxes.y"), QString("-0.98"));
    // The student expands the struct; the next tick keeps it open and marks the field that changed.
    item->setExpanded(true);
    panel.setValues({{"stopped at", "ctl.c:53"},
                     {"sensors", QString(sensors).replace("bumpLeft = 1 '\\001'", "bumpLeft = 0 '\\000'")},
                     {"accelAxes.x", "0.012"},
                     {"accelAxes.y", "-0.98"}});
    const auto again = panel.findItems("sensors", Qt::MatchExactly | Qt::MatchRecursive);
    ASSERT_EQ(again.size(), 1);
    EXPECT_EQ(again.first(), item) << "the struct row was rebuilt (its expansion lost)";
    EXPECT_TRUE(item->isExpanded());
    const auto bump = panel.findItems("bumpLeft", Qt::MatchExactly | Qt::MatchRecursive);
    ASSERT_EQ(bump.size(), 1);
    EXPECT_EQ(bump.first()->text(1), QString("0 '\\000'"));
    EXPECT_TRUE(bump.first()->font(1).bold()) << "the changed field is not bold";
    EXPECT_FALSE(panel.findItems("TimeStamp", Qt::MatchExactly | Qt::MatchRecursive).first()->font(1).bold());
    // A variable that is gone is removed with its fields.
    panel.setValues({{"stopped at", "ctl.c:54"}});
    EXPECT_TRUE(panel.value("sensors.TimeStamp").isEmpty());
    EXPECT_EQ(panel.topLevelItemCount(), 1);
}

// #17: a long guard pushed the Verdict column off the right edge of the Why not? dock.
TEST(WhyNotPanel, ALongGuardDoesNotPushTheVerdictOffScreen)
{
    test::ensureApp();
    WhyNotPanel panel;
    panel.resize(740, 180);   // the bottom-left dock at 1280x720
    panel.show();
    WhyNotView view;
    view.state = "DRIVE";
    const QString guard = "abs(netDistance - distanceAtManeuverStart) >= SIDE_LENGTH_MM && !sensors.bumps_wheelDrops.bumpLeft"
                          " && !sensors.bumps_wheelDrops.bumpRight && !sensors.cliffCenter";
    view.lines.push_back({"t3", "RUNNING -> PAUSE_WAIT_BUTTON_RELEASE", 1, "sensors.buttons.B0", "false", false,
                          "sensors.buttons.B0 = 0"});
    view.lines.push_back({"t5", "DRIVE -> TURN", 1, guard, "false: abs(...) >= SIDE_LENGTH_MM", false,
                          "netDistance = 812, distanceAtManeuverStart = 700, SIDE_LENGTH_MM = 250"});
    panel.setView(view);
    QApplication::processEvents();
    QTreeWidget *table = panel.table();
    int verdict = -1;
    for (int c = 0; c < table->columnCount(); ++c)
        if (table->headerItem()->text(c) == "Verdict")
            verdict = c;
    ASSERT_GE(verdict, 0);
    const int right = table->header()->sectionViewportPosition(verdict) + table->header()->sectionSize(verdict);
    EXPECT_LE(right, table->viewport()->width()) << "the verdict column ends off-screen";
    const QFontMetrics fm(table->font());
    for (int i = 0; i < table->topLevelItemCount(); ++i) {
        QTreeWidgetItem *item = table->topLevelItem(i);
        EXPECT_GE(table->header()->sectionSize(verdict), fm.horizontalAdvance(item->text(verdict)))
            << "verdict cut: " << item->text(verdict).toStdString();
        for (int c = 0; c < table->columnCount(); ++c) {
            EXPECT_EQ(item->toolTip(c), item->text(c)) << "column " << c;
        }
    }
}

} // namespace
} // namespace ks::app
