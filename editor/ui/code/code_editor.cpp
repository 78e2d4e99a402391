// code_editor.cpp - QScintilla set-up for course C: lexer, margins, markers with hover text, completion.
#include "code/code_editor.h"

#include "code/course_api.h"

#include <QFontDatabase>
#include <QImage>
#include <QPainter>
#include <QPainterPath>
#include <QToolTip>

#include <Qsci/qscilexercpp.h>

namespace ks::editor {
namespace {
constexpr int kNumberMargin = 0;
constexpr int kMarkerMargin = 1;
constexpr int kFoldMargin = 2;

/** The margin symbols of compiler messages: shapes no breakpoint uses. */
QImage errorSymbol()
{
    QImage im(14, 14, QImage::Format_ARGB32_Premultiplied);
    im.fill(Qt::transparent);
    QPainter p(&im);
    p.setRenderHint(QPainter::Antialiasing);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(200, 30, 30));
    p.drawRoundedRect(QRectF(0.5, 0.5, 13, 13), 2, 2);
    p.setPen(QPen(Qt::white, 2.2, Qt::SolidLine, Qt::RoundCap));
    p.drawLine(QPointF(4, 4), QPointF(10, 10));
    p.drawLine(QPointF(10, 4), QPointF(4, 10));
    return im;
}

QImage warningSymbol()
{
    QImage im(14, 14, QImage::Format_ARGB32_Premultiplied);
    im.fill(Qt::transparent);
    QPainter p(&im);
    p.setRenderHint(QPainter::Antialiasing);
    QPainterPath triangle;
    triangle.moveTo(7, 0.5);
    triangle.lineTo(13.5, 13.5);
    triangle.lineTo(0.5, 13.5);
    triangle.closeSubpath();
    p.fillPath(triangle, QColor(235, 170, 0));
    p.setPen(QPen(QColor(60, 40, 0), 2, Qt::SolidLine, Qt::RoundCap));
    p.drawLine(QPointF(7, 5), QPointF(7, 9));
    p.drawPoint(QPointF(7, 11.5));
    return im;
}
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

    m_errorMarker = markerDefine(errorSymbol());
    m_warningMarker = markerDefine(warningSymbol());
    m_errorBackground = markerDefine(QsciScintilla::Background);
    setMarkerBackgroundColor(QColor(255, 226, 226), m_errorBackground);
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
    connect(this, &QsciScintillaBase::SCN_MODIFIED, this,
            [this](int position, int type, const char *, int, int, int, int, int, int, int) {
                onTextModified(position, type);
            });
}

CodeEditor::~CodeEditor() = default;

void CodeEditor::setMarkers(const QList<CodeMarker> &markers)
{
    markerDeleteAll(m_errorMarker);
    markerDeleteAll(m_warningMarker);
    markerDeleteAll(m_errorBackground);
    clearIndicatorRange(0, 0, lines(), 0, m_errorIndicator);
    clearIndicatorRange(0, 0, lines(), 0, m_warningIndicator);
    m_markers = markers;
    m_markerHandles.clear();
    for (const CodeMarker &m : markers) {
        m_markerHandles.push_back(-1);
        if (m.line < 1 || m.line > lines())
            continue;
        const int line0 = m.line - 1;
        m_markerHandles.back() = markerAdd(line0, m.error ? m_errorMarker : m_warningMarker);
        if (m.error)
            markerAdd(line0, m_errorBackground);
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

void CodeEditor::onTextModified(int position, int modificationType)
{
    if (!(modificationType & (SC_MOD_INSERTTEXT | SC_MOD_DELETETEXT)) || m_markers.isEmpty())
        return;
    // Markers follow their lines through Scintilla's handles.
    for (int i = 0; i < m_markers.size(); ++i)
        if (m_markerHandles[i] >= 0)
            m_markers[i].line = markerLine(m_markerHandles[i]) + 1;
    int line0 = 0, index = 0;
    lineIndexFromPosition(position, &line0, &index);
    clearMarkedLine(line0);
}

void CodeEditor::clearMarkedLine(int line0)
{
    bool any = false;
    for (int i = m_markers.size() - 1; i >= 0; --i) {
        if (m_markerHandles[i] < 0 || m_markers[i].line != line0 + 1)
            continue;
        markerDeleteHandle(m_markerHandles[i]);
        m_markers.removeAt(i);
        m_markerHandles.removeAt(i);
        any = true;
    }
    if (!any)
        return;
    markerDelete(line0, m_errorBackground);
    clearIndicatorRange(line0, 0, line0, lineLength(line0), m_errorIndicator);
    clearIndicatorRange(line0, 0, line0, lineLength(line0), m_warningIndicator);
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
