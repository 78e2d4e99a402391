// console_panel.h - the run console: the controller's printf output and run events, bounded in size.
#pragma once

#include <QPlainTextEdit>

namespace ks::app {

/** Read-only log. Lines are prefixed with the simulated time; events stand out in colour. */
class ConsolePanel : public QPlainTextEdit {
    Q_OBJECT
public:
    enum class Kind { Output, Event, Error };
    explicit ConsolePanel(QWidget *parent = nullptr);

    /** Appends one line; `t_s` < 0 means no time stamp. */
    void appendLine(const QString &text, Kind kind = Kind::Output, double t_s = -1.0);
    /** Every line appended so far as plain text (tests and copy). */
    QString plainText() const { return toPlainText(); }
    /** Long lines wrap at the panel's width (off by default: a table's rows stay rows; context menu). */
    void setWrapLines(bool on);
    bool wrapsLines() const { return lineWrapMode() != QPlainTextEdit::NoWrap; }

protected:
    void contextMenuEvent(QContextMenuEvent *event) override;
};

} // namespace ks::app
