// code_editor.cpp - QScintilla set-up for course C: lexer, margins, markers with hover text, completion.
#include "code/code_editor.h"

#include "code/course_api.h"

#include <QFontDatabase>
#include <QToolTip>

#include <Qsci/qscilexercpp.h>

namespace ks::editor {
namespace {
constexpr int kNumberMargin = 0;
constexpr int kMarkerMargin = 1;
constexpr int kFoldMargin = 2;
} // namespace

CodeEditor::CodeEditor(QWidget *parent) : QsciScintilla(parent)
{
    const QFont mono = QFontDatabase::systemFont(QFontDatabase::FixedFont);
    m_lexer = new QsciLexerCPP(this);
    m_lexer->setDefaultFont(mono);
    m_lexer->setFont(mono);
    m_lexer->setFoldCompact(false);
    setLexer(m_lexer);
    setUtf8(true);

    m_apis = new CourseApis(m_lexer);
    setAutoCompletionSource(QsciScintilla::AcsAll);
    setAutoCompletionThreshold(2);
    setAutoCompletionCaseSensitivity(true);
    setAutoCompletionReplaceWord(false);

    setMarginType(kNumberMargin, QsciScintilla::NumberMargin);
    setMarginsFont(mono);
    setMarginWidth(kNumberMargin, QStringLiteral("00000"));
    setMarginLineNumbers(kNumberMargin, true);
    setMarginType(kMarkerMargin, QsciScintilla::SymbolMargin);
    setMarginWidth(kMarkerMargin, 16);
    setMarginSensitivity(kMarkerMargin, true);
    setFolding(QsciScintilla::BoxedTreeFoldStyle, kFoldMargin);

    m_errorMarker = markerDefine(QsciScintilla::Circle);
    setMarkerBackgroundColor(QColor(220, 40, 40), m_errorMarker);
    setMarkerForegroundColor(QColor(120, 0, 0), m_errorMarker);
    m_warningMarker = markerDefine(QsciScintilla::Circle);
    setMarkerBackgroundColor(QColor(240, 180, 0), m_warningMarker);
    setMarkerForegroundColor(QColor(120, 80, 0), m_warningMarker);
    m_breakpointMarker = markerDefine(QsciScintilla::RightArrow);
    setMarkerBackgroundColor(QColor(180, 0, 120), m_breakpointMarker);
    m_debugMarker = markerDefine(QsciScintilla::Rectangle);
    setMarkerBackgroundColor(QColor(180, 0, 120), m_debugMarker);
    setMarkerForegroundColor(QColor(255, 255, 255), m_debugMarker);
    m_executionMarker = markerDefine(QsciScintilla::RightTriangle);
    setMarkerBackgroundColor(QColor(240, 170, 0), m_executionMarker);
    m_executionBackground = markerDefine(QsciScintilla::Background);
    setMarkerBackgroundColor(QColor(255, 243, 200), m_executionBackground);
    setMarginMarkerMask(kMarkerMargin, (1 << m_errorMarker) | (1 << m_warningMarker) |
                                           (1 << m_breakpointMarker) | (1 << m_debugMarker) |
                                           (1 << m_executionMarker));
    m_errorIndicator = indicatorDefine(QsciScintilla::SquiggleIndicator);
    setIndicatorForegroundColor(QColor(220, 40, 40), m_errorIndicator);
    m_warningIndicator = indicatorDefine(QsciScintilla::SquiggleIndicator);
    setIndicatorForegroundColor(QColor(220, 160, 0), m_warningIndicator);

    setIndentationsUseTabs(false);
    setIndentationWidth(4);
    setTabWidth(4);
    setAutoIndent(true);
    setBraceMatching(QsciScintilla::SloppyBraceMatch);
    setCaretLineVisible(true);
    setCaretLineBackgroundColor(QColor(245, 245, 230));
    setEdgeMode(QsciScintilla::EdgeLine);
    setEdgeColumn(100);

    SendScintilla(SCI_SETMOUSEDWELLTIME, 400);
    connect(this, &QsciScintillaBase::SCN_DWELLSTART, this, &CodeEditor::onDwellStart);
    connect(this, &QsciScintillaBase::SCN_DWELLEND, this, [] { QToolTip::hideText(); });
    connect(this, &QsciScintilla::marginClicked, this, &CodeEditor::onMarginClicked);
}

CodeEditor::~CodeEditor() = default;

void CodeEditor::setMarkers(const QList<CodeMarker> &markers)
{
    markerDeleteAll(m_errorMarker);
    markerDeleteAll(m_warningMarker);
    clearIndicatorRange(0, 0, lines(), 0, m_errorIndicator);
    clearIndicatorRange(0, 0, lines(), 0, m_warningIndicator);
    m_markers = markers;
    for (const CodeMarker &m : markers) {
        if (m.line < 1 || m.line > lines())
            continue;
        const int line0 = m.line - 1;
        markerAdd(line0, m.error ? m_errorMarker : m_warningMarker);
        const int len = lineLength(line0);
        int from = m.column > 0 ? m.column - 1 : 0;
        if (from >= len)
            from = 0;
        // Underline the word at the column (or the whole line when the column is unknown).
        int to = len;
        if (m.column > 0) {
            const QString lineText = text(line0);
            to = from;
            while (to < lineText.size() && (lineText[to].isLetterOrNumber() || lineText[to] == '_'))
                ++to;
            if (to == from)
                to = qMin(from + 1, len);
        }
        fillIndicatorRange(line0, from, line0, to, m.error ? m_errorIndicator : m_warningIndicator);
    }
}

QString CodeEditor::markerMessage(int line) const
{
    QStringList parts;
    for (const CodeMarker &m : m_markers) {
        if (m.line == line)
            parts << (m.error ? tr("error: %1") : tr("warning: %1")).arg(m.message);
    }
    return parts.join(QLatin1Char('\n'));
}

void CodeEditor::goToLine(int line, int column)
{
    const int line0 = qBound(0, line - 1, qMax(0, lines() - 1));
    setCursorPosition(line0, qMax(0, column - 1));
    ensureLineVisible(line0);
    SendScintilla(SCI_SCROLLCARET);
    setFocus();
}

int CodeEditor::currentLine() const
{
    int line = 0, index = 0;
    getCursorPosition(&line, &index);
    return line + 1;
}

void CodeEditor::setDebugMarkLines(const QSet<int> &lines)
{
    markerDeleteAll(m_debugMarker);
    m_debugMarks = lines;
    for (int line : lines)
        if (line >= 1 && line <= this->lines())
            markerAdd(line - 1, m_debugMarker);
}

void CodeEditor::setExecutionLine(int line)
{
    markerDeleteAll(m_executionMarker);
    markerDeleteAll(m_executionBackground);
    m_executionLine = line >= 1 && line <= lines() ? line : 0;
    if (!m_executionLine)
        return;
    markerAdd(m_executionLine - 1, m_executionMarker);
    markerAdd(m_executionLine - 1, m_executionBackground);
    ensureLineVisible(m_executionLine - 1);
}

void CodeEditor::toggleBreakpoint(int line)
{
    const bool on = !m_breakpoints.contains(line);
    if (on) {
        m_breakpoints.insert(line);
        markerAdd(line - 1, m_breakpointMarker);
    } else {
        m_breakpoints.remove(line);
        markerDelete(line - 1, m_breakpointMarker);
    }
    emit breakpointToggled(line, on);
}

void CodeEditor::onDwellStart(int position, int x, int y)
{
    // Over the margin Scintilla reports position -1: find the line from the y coordinate instead.
    int line0 = -1;
    if (position >= 0) {
        int index = 0;
        lineIndexFromPosition(position, &line0, &index);
    } else {
        const long pos = SendScintilla(SCI_POSITIONFROMPOINT, static_cast<unsigned long>(x + 200),
                                       static_cast<long>(y));
        if (pos >= 0) {
            int index = 0;
            lineIndexFromPosition(static_cast<int>(pos), &line0, &index);
        }
    }
    const QString message = line0 >= 0 ? markerMessage(line0 + 1) : QString();
    if (!message.isEmpty())
        QToolTip::showText(viewport()->mapToGlobal(QPoint(x, y)), message, this);
}

void CodeEditor::onMarginClicked(int margin, int line, Qt::KeyboardModifiers)
{
    if (margin == kMarkerMargin)
        toggleBreakpoint(line + 1);
}

} // namespace ks::editor
