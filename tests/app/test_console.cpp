// test_console.cpp - the console keeps a table's rows as rows (the grade report did wrap at 1280x720).
#include "gui_test_support.h"

#include "gui/console_panel.h"

#include <gtest/gtest.h>

#include <QApplication>
#include <QScrollBar>
#include <QTextBlock>
#include <QTextLayout>

using ks::app::ConsolePanel;

namespace {
/** Visual lines of every block (1 each when nothing wraps). */
std::vector<int> linesPerBlock(const ConsolePanel &console)
{
    std::vector<int> lines;
    for (QTextBlock b = console.document()->firstBlock(); b.isValid(); b = b.next())
        lines.push_back(b.layout() ? b.layout()->lineCount() : 0);
    return lines;
}
} // namespace

TEST(Console, AGradeReportTableKeepsItsRowsAtTheLaptopConsoleWidth)
{
    ks::app::test::ensureApp();
    ConsolePanel console;
    console.resize(620, 180);   // the console's share of a 1280x720 window beside the Plots
    console.show();
    const QStringList table = {
        QStringLiteral("requirement                               verdict  runs failed  first failure"),
        QStringLiteral("R1   startup waits for Play               pass     0 of 17"),
        QStringLiteral("R4a  cliff avoidance                      FAIL     3 of 17      t = 4.32 s  cliff-ahead seed 1  "
                       "reproduce: kobuki-studio run c.c --suite navigation --scenario cliff-ahead --seed 1"),
        QStringLiteral("R6   never rotates more than 180 degrees  pass     0 of 17")};
    for (const QString &row : table)
        console.appendLine(row, ConsolePanel::Kind::Event);
    QApplication::processEvents();
    const std::vector<int> lines = linesPerBlock(console);
    ASSERT_EQ(lines.size(), size_t(table.size()));
    for (size_t i = 0; i < lines.size(); ++i)
        EXPECT_EQ(lines[i], 1) << "row " << i << " of the table wrapped into " << lines[i] << " lines";
    EXPECT_GT(console.horizontalScrollBar()->maximum(), 0) << "the long row cannot be scrolled to";
    EXPECT_FALSE(console.wrapsLines());

    // Control: with wrapping on (the context menu's "Wrap long lines") the long row does wrap.
    console.setWrapLines(true);
    QApplication::processEvents();
    EXPECT_GT(linesPerBlock(console)[2], 1) << "the control failed: the long row fits without wrapping";
    EXPECT_TRUE(console.wrapsLines());
}
