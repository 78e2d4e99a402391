// chart_editor.h - the statechart editor widget the IDE puts in a tab: diagram, palette, properties, C.
#pragma once

#include "ks/codegen/codegen.h"
#include "ks/editor/chart_document.h"

#include <QSet>
#include <QWidget>

class QGraphicsView;
class QLineEdit;
class QListWidget;
class QPlainTextEdit;
class QStackedWidget;
class QTableWidget;
class QSpinBox;
class QAction;
class QActionGroup;
class QTimer;

namespace ks::editor {

class ChartScene;
class ChartView;
struct ChartLoadResult;

/**
 * A chart editor: toolbar and palette (select, state, initial, history, connect), the diagram,
 * a property panel for the selection, the validation list and the generated C (read-only).
 * Every change goes through document() and can be undone. Selecting an element selects its
 * generated C lines (generatedLinesSelected) and back (selectElementAtGeneratedLine).
 */
class ChartEditor : public QWidget {
    Q_OBJECT
public:
    /** Below this width the panels start hidden (the diagram needs the room more). */
    static constexpr int kPanelsFromWidth = 1000;
    explicit ChartEditor(QWidget *parent = nullptr);
    ~ChartEditor() override;

    /** Opens a chart; false with *error (file:line: message lines) on failure. */
    bool load(const QString &path, QString *error = nullptr);
    /** Opens chart XML read elsewhere (e.g. a recovery file); `path` becomes the document's file. */
    bool loadBytes(const QByteArray &xml, const QString &path, QString *error = nullptr);
    /** Starts a new, untitled chart: an initial state and one state, ready to draw on. */
    void newChart();
    /** Saves to path (or the current file). */
    bool save(const QString &path = QString(), QString *error = nullptr);
    ChartDocument *document() const { return m_doc; }
    ChartScene *scene() const { return m_scene; }
    QGraphicsView *view() const;
    QStringList selectedIds() const;
    /** The highlighted active state and the flashing transition (debugger), empty if none. */
    QString activeState() const;
    QString flashedTransition() const;
    /** The C generated from the current chart (ok == false while the chart has errors). */
    const codegen::GeneratedCode &generatedCode() const { return m_code; }
    /** Exports the diagram as .png or .svg (by extension). */
    bool exportImage(const QString &path, QString *error = nullptr);
    /** The inline rename field (visible while renaming). */
    QLineEdit *renameEditor() const { return m_rename; }
    /**
     * The toolbar's Undo and Redo (Ctrl+Z, Ctrl+Shift+Z while the editor has focus). A host window
     * with its own Edit menu clears their shortcuts so each key has one action.
     */
    QAction *undoAction() const { return m_undoAction; }
    QAction *redoAction() const { return m_redoAction; }
    /** The findings shown in the validation list. */
    const ChartDiagnostics &diagnostics() const { return m_diagnostics; }

public slots:
    /** Highlights the active state while simulating (empty = none). */
    void setActiveState(const QString &id);
    /**
     * Highlights the transition that just fired for `duration_ms` (debugger); empty clears. The
     * highlight stays while the run is stopped when duration_ms is 0.
     */
    void flashTransition(const QString &id, int duration_ms = 700);
    /**
     * Diagram only (palette, properties and generated C hidden), e.g. while debugging; "Panels"
     * toggles. Until either is used, the editor is compact while narrower than kPanelsFromWidth.
     */
    void setCompact(bool compact);
    bool isCompact() const;
    /** States and transitions with a debugger breakpoint (drawn with a marker dot). */
    void setBreakpointMarks(const QSet<QString> &ids);
    /** Selects one element (e.g. from a click in the C code). */
    void selectElement(const QString &id);
    /** Selects the element generated at a line of the C code. */
    void selectElementAtGeneratedLine(int line);
    void startRename(const QString &id);
    /** Same as autoLayout() (the older name of the toolbar's layout command). */
    void tidyLayout();
    /**
     * Lays the whole chart out with Graphviz dot (undoable, "Auto layout", Ctrl+L); false (and a
     * finding) when dot failed and the simple layered layout was used.
     */
    bool autoLayout();
    /** Compiles the generated C (cc -fsyntax-only) and marks the elements with errors. */
    void checkCompiles();
    void copySelection();
    void paste();
    void deleteSelection();
    void zoomBy(double factor);
    /** Fits the chart into the view (never above zoom 1) and keeps it fitted while the view resizes. */
    void zoomToFit();

public:
    /** The view's zoom (1 = the diagram's fonts at their point size). */
    double zoom() const;

signals:
    void selectionChanged(const QStringList &ids);
    /** Lines (1-based) of the generated C that belong to the selection. */
    void generatedLinesSelected(const QVector<int> &lines);
    void generatedCodeChanged();
    void modificationChanged(bool modified);
    /** "Toggle breakpoint" on a state or transition (diagram context menu). */
    void breakpointToggleRequested(const QString &id);

private:
    void buildUi();
    void fitView();
    void showPanels(bool on);
    void resizeEvent(QResizeEvent *e) override;
    void onSemanticsChanged();
    void onSelection(const QStringList &ids);
    void refreshProperties();
    void commitRename();
    void refreshDiagnostics(const ChartDiagnostics &extra = {});
    bool apply(const ChartLoadResult &result, const QString &path, QString *error);

    ChartDocument *m_doc;
    ChartScene *m_scene;
    ChartView *m_view = nullptr;
    QActionGroup *m_tools = nullptr;
    QLineEdit *m_rename = nullptr;
    QString m_renaming;
    QStackedWidget *m_props = nullptr;
    QListWidget *m_diagList = nullptr;
    QPlainTextEdit *m_codeView = nullptr;
    // property widgets
    QLineEdit *m_chartName = nullptr, *m_stateName = nullptr, *m_guard = nullptr;
    QPlainTextEdit *m_chartComment = nullptr, *m_entry = nullptr, *m_during = nullptr, *m_exit = nullptr,
                   *m_stateComment = nullptr, *m_action = nullptr, *m_transComment = nullptr;
    QSpinBox *m_after = nullptr, *m_priority = nullptr;
    QTableWidget *m_vars = nullptr;
    bool m_refreshing = false;
    QTimer *m_flashTimer = nullptr;
    QWidget *m_palette = nullptr;
    QWidget *m_side = nullptr;
    QAction *m_panelsAction = nullptr;
    bool m_panelsAuto = true;
    QAction *m_undoAction = nullptr;
    QAction *m_redoAction = nullptr;
    codegen::GeneratedCode m_code;
    ChartDiagnostics m_diagnostics, m_compileDiagnostics;
};

/** Renders a chart file to .png or .svg without showing a window (needs a QApplication). */
bool exportChartFile(const QString &chartPath, const QString &outPath, QString *error = nullptr);

} // namespace ks::editor
