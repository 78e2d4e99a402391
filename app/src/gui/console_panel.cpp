// console_panel.cpp - appends coloured, time-stamped lines; Qt caps the block count.
#include "gui/console_panel.h"

#include <QAction>
#include <QContextMenuEvent>
#include <QFontDatabase>
#include <QMenu>
#include <QTextCursor>

namespace ks::app {

ConsolePanel::ConsolePanel(QWidget *parent) : QPlainTextEdit(parent)
{
    setReadOnly(true);
    setMaximumBlockCount(5000);
    setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
    setPlaceholderText(tr("The controller's printf output and run events appear here."));
    // Tables (the grade report, a controller's printf columns) keep their rows: a long line scrolls
    // sideways instead of wrapping into the next row. The context menu turns wrapping on.
    setLineWrapMode(QPlainTextEdit::NoWrap);
}

void ConsolePanel::setWrapLines(bool on)
{
    setLineWrapMode(on ? QPlainTextEdit::WidgetWidth : QPlainTextEdit::NoWrap);
}

void ConsolePanel::contextMenuEvent(QContextMenuEvent *event)
{
    QMenu *menu = createStandardContextMenu(event->pos());
    menu->addSeparator();
    QAction *wrap = menu->addAction(tr("Wrap long lines"));
    wrap->setCheckable(true);
    wrap->setChecked(wrapsLines());
    connect(wrap, &QAction::toggled, this, &ConsolePanel::setWrapLines);
    menu->exec(event->globalPos());
    delete menu;
}

void ConsolePanel::appendLine(const QString &text, Kind kind, double t_s)
{
    QString line = t_s >= 0 ? QStringLiteral("[%1 s] %2").arg(t_s, 7, 'f', 2).arg(text) : text;
    const char *style = "";
    if (kind == Kind::Event)
        style = "color:#1060c0;";
    else if (kind == Kind::Error)
        style = "color:#c02020;font-weight:bold;";
    // white-space:pre keeps the controller's own spacing (tables printed with printf).
    appendHtml(QStringLiteral("<span style=\"white-space:pre;%1\">%2</span>")
                   .arg(QLatin1String(style), line.toHtmlEscaped()));
}

} // namespace ks::app
