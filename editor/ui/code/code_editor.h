// code_editor.h - the C code editor: QScintilla with the C lexer, compiler markers, course API completion.
#pragma once

#include <QList>
#include <QSet>
#include <QString>

#include <Qsci/qsciscintilla.h>

class QsciAbstractAPIs;
class QsciLexerCPP;

namespace ks::editor {

/** A compiler message attached to a line of the edited file. Lines and columns are 1-based. */
struct CodeMarker {
    int line = 0;
    int column = 0;          ///< 0 = whole line
    bool error = true;       ///< false = warning
    QString message;
};

/**
 * The controller editor. Line numbers, folding, C syntax colours, a marker margin with errors
 * and warnings (message on hover, wavy underline at the column), a breakpoint margin (F9,
 * reserved for the debugger) and autocompletion of the course API (sensor fields etc.).
 */
class CodeEditor : public QsciScintilla {
    Q_OBJECT
public:
    explicit CodeEditor(QWidget *parent = nullptr);
    ~CodeEditor() override;

    /**
     * Replaces all compiler markers (an empty list clears them). An error is a red square with a
     * white cross plus a pale red line and a squiggle (never a red dot: that is what students know as
     * a breakpoint); a warning an amber triangle. Markers move with the text; editing a marked line
     * removes that line's markers (the next build says whether the fix worked).
     */
    void setMarkers(const QList<CodeMarker> &markers);
    QList<CodeMarker> markers() const { return m_markers; }
    /** Messages of the markers on a 1-based line, joined by newlines; empty if none. */
    QString markerMessage(int line) const;

    /** Moves the cursor to a 1-based line and column, centres it and focuses the editor. */
    void goToLine(int line, int column = 1);
    /** 1-based line of the cursor. */
    int currentLine() const;

    /** The marker numbers of the error and warning symbols (for QScintilla's SCI_MARKER* calls). */
    int errorMarkerNumber() const { return m_errorMarker; }
    int warningMarkerNumber() const { return m_warningMarker; }
    int breakpointMarkerNumber() const { return m_breakpointMarker; }

    /** Breakpoint lines (1-based) toggled with F9 or a margin click; the debugger reads them. */
    QSet<int> breakpoints() const { return m_breakpoints; }
    void toggleBreakpoint(int line);

    /** Lines (1-based) of the debugger's state/condition breakpoints (a diamond in the margin). */
    void setDebugMarkLines(const QSet<int> &lines);
    QSet<int> debugMarkLines() const { return m_debugMarks; }
    /** Marks the line the debugger stopped at (arrow + highlight) and scrolls to it; 0 clears. */
    void setExecutionLine(int line);
    int executionLine() const { return m_executionLine; }

signals:
    void breakpointToggled(int line, bool enabled);

private:
    void onDwellStart(int position, int x, int y);
    void onMarginClicked(int margin, int line, Qt::KeyboardModifiers modifiers);
    /** After an edit: markers follow their lines; the edited line's compiler markers go. */
    void onTextModified(int position, int modificationType);
    void clearMarkedLine(int line0);

    QsciLexerCPP *m_lexer = nullptr;
    QsciAbstractAPIs *m_apis = nullptr;
    QList<CodeMarker> m_markers;
    QList<int> m_markerHandles;   ///< Scintilla handle of each m_markers entry (follows edits), -1 = off-file
    QSet<int> m_breakpoints;
    int m_errorMarker = -1;
    int m_warningMarker = -1;
    int m_errorBackground = -1;
    int m_breakpointMarker = -1;
    int m_debugMarker = -1;
    int m_executionMarker = -1;
    int m_executionBackground = -1;
    QSet<int> m_debugMarks;
    int m_executionLine = 0;
    int m_errorIndicator = -1;
    int m_warningIndicator = -1;
};

} // namespace ks::editor
