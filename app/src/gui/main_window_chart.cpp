// main_window_chart.cpp - the statechart as a document (new/open/save/revert, autosave, disk changes) and the
// Save/Undo/Redo actions that follow the current tab.
#include "gui/main_window.h"

#include "code/code_editor.h"
#include "gui/console_panel.h"
#include "gui/diagnostics_panel.h"
#include "gui/document_file.h"
#include "gui/run_controller.h"
#include "gui/workspace.h"
#include "gui/world_document.h"

#include "chart_editor.h"
#include "ks/codegen/chart_to_c.h"
#include "ks/codegen/import_c.h"
#include "ks/editor/chart_file.h"
#include "ks/sim/world.h"

#include <QAction>
#include <QApplication>
#include <QDir>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTabWidget>
#include <QUndoStack>

namespace ks::app {
namespace {

/** The autosave of a chart that has no file yet (offered back at the next start). */
QString untitledChartRecoveryPath()
{
    return QDir(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation))
        .filePath(QStringLiteral("recovery/untitled.scxml"));
}

QString chartFilter() { return QObject::tr("Statecharts (*.scxml)"); }

} // namespace

// ---- actions ----

void MainWindow::createDocumentActions(QMenu *file, QMenu *edit)
{
    m_chartFile = new DocumentFile(this);
    m_chartFile->setUntitledAutosavePath(untitledChartRecoveryPath());
    connect(m_chartFile, &DocumentFile::changedOnDisk, this, &MainWindow::onChartChangedOnDisk);
    m_chartDocument = std::make_unique<FunctionDocument>(
        [this] { return chartPath().isEmpty() ? tr("the untitled statechart") : QFileInfo(chartPath()).fileName(); },
        [this] { return chartModified(); }, [this](QString *error) {
            if (error)
                error->clear();   // saveChart() shows its own errors (and a cancelled Save As is none)
            return saveChart();
        },
        [this] {
            m_chartFile->discardRecovery();
            m_chart->document()->markSaved(chartPath());   // nothing left to save or recover
        });
    m_chooseSaveFile = [this](const QString &title, const QString &suggested, const QString &filter) {
        return QFileDialog::getSaveFileName(this, title, suggested, filter);
    };

    file->addSeparator();
    // One action per command; what it acts on follows the current tab (updateEditActions).
    m_saveAction = file->addAction(tr("&Save"), QKeySequence::Save, this, [this] {
        if (chartTabIsCurrent())
            saveChart();
        else
            save();
    });
    m_saveAction->setObjectName(QStringLiteral("saveAction"));
    m_saveAsAction = file->addAction(tr("Save &as..."), QKeySequence::SaveAs, this, [this] {
        if (chartTabIsCurrent())
            onSaveChartAsAction();
        else
            onSaveAsAction();
    });
    m_saveAsAction->setObjectName(QStringLiteral("saveAsAction"));
    file->addSeparator();
    file->addAction(tr("New s&tatechart"), this, [this] { newChart(); })
        ->setToolTip(tr("A new, empty statechart (an initial state and one state) to draw on"));
    file->addAction(tr("New statechart from te&mplate"), this, [this] { newChartFromTemplate(); });
    file->addAction(tr("Open statec&hart..."), this, &MainWindow::onOpenChartAction);
    QAction *revert = file->addAction(tr("Re&vert statechart"), this, [this] { revertChart(); });
    revert->setObjectName(QStringLiteral("revertChartAction"));
    file->addAction(tr("&Import C as statechart..."), this, &MainWindow::onImportCAction)
        ->setToolTip(tr("Turn a controller .c in the course template's shape into a new statechart"));
    QAction *exportDiagram = file->addAction(tr("E&xport diagram..."), this, &MainWindow::onExportDiagramAction);
    exportDiagram->setToolTip(tr("Save the statechart as a PNG or SVG picture (for lab reports)"));

    m_undoAction = edit->addAction(tr("&Undo"), QKeySequence::Undo, this, [this] {
        if (chartTabIsCurrent())
            m_chart->document()->undoStack()->undo();
        else
            m_editor->undo();
    });
    m_undoAction->setObjectName(QStringLiteral("undoAction"));
    m_redoAction = edit->addAction(tr("&Redo"), QKeySequence::Redo, this, [this] {
        if (chartTabIsCurrent())
            m_chart->document()->undoStack()->redo();
        else
            m_editor->redo();
    });
    m_redoAction->setObjectName(QStringLiteral("redoAction"));
    // Ctrl+Shift+Z on every platform (the platform's own Redo keys, e.g. Ctrl+Y, stay too).
    QList<QKeySequence> redoKeys = QKeySequence::keyBindings(QKeySequence::Redo);
    const QKeySequence ctrlShiftZ(Qt::CTRL | Qt::SHIFT | Qt::Key_Z);
    if (!redoKeys.contains(ctrlShiftZ))
        redoKeys.prepend(ctrlShiftZ);
    m_redoAction->setShortcuts(redoKeys);
    connect(file, &QMenu::aboutToShow, this, [this, revert, exportDiagram] {
        revert->setEnabled(chartModified() && !chartPath().isEmpty());
        exportDiagram->setEnabled(m_chart != nullptr);
    });
    connect(m_tabs, &QTabWidget::currentChanged, this, [this] {
        updateEditActions();
        updateTitle();
    });
    connect(m_editor, &QsciScintilla::textChanged, this, &MainWindow::updateEditActions);
    // Leaving the window (another program, a dialog of the desktop) autosaves at once.
    connect(qApp, &QGuiApplication::applicationStateChanged, this, [this](Qt::ApplicationState state) {
        if (state != Qt::ApplicationActive)
            autosaveNow();
    });
    updateEditActions();
}

void MainWindow::updateEditActions()
{
    if (!m_undoAction)
        return;
    if (chartTabIsCurrent()) {
        QUndoStack *stack = m_chart->document()->undoStack();
        m_undoAction->setEnabled(stack->canUndo());
        m_redoAction->setEnabled(stack->canRedo());
        m_undoAction->setText(stack->canUndo() ? tr("&Undo %1").arg(stack->undoText()) : tr("&Undo"));
        m_redoAction->setText(stack->canRedo() ? tr("&Redo %1").arg(stack->redoText()) : tr("&Redo"));
        const QString name = chartPath().isEmpty() ? tr("untitled statechart") : QFileInfo(chartPath()).fileName();
        m_saveAction->setText(tr("&Save %1").arg(name));
    } else {
        m_undoAction->setEnabled(m_editor->isUndoAvailable());
        m_redoAction->setEnabled(m_editor->isRedoAvailable());
        m_undoAction->setText(tr("&Undo"));
        m_redoAction->setText(tr("&Redo"));
        m_saveAction->setText(m_workspace->isOpen()
                                  ? tr("&Save %1").arg(QFileInfo(m_workspace->controllerPath()).fileName())
                                  : tr("&Save"));
    }
}

// ---- open, new, save ----

bool MainWindow::openDocument(const QString &path)
{
    const QString suffix = QFileInfo(path).suffix().toLower();
    if (suffix == QLatin1String("scxml"))
        return openChart(path);
    if (suffix == QLatin1String("json"))
        return openWorldFile(path);
    if (suffix == QLatin1String("kslog") || QFileInfo(path).fileName().contains(QLatin1String(".kslog.")))
        return openRobotLog(path);   // a robot log, also a rotated segment (run.kslog.1)
    return openController(path);
}

ks::editor::ChartEditor *MainWindow::ensureChartEditor()
{
    if (m_chart)
        return m_chart;
    m_chart = new ks::editor::ChartEditor(this);
    // The window's Edit menu undoes and redoes the chart: its tool bar buttons keep no shortcut.
    m_chart->undoAction()->setShortcut({});
    m_chart->redoAction()->setShortcut({});
    m_tabs->addTab(m_chart, tr("Statechart"));
    connectChartDebugging();
    QUndoStack *stack = m_chart->document()->undoStack();
    connect(stack, &QUndoStack::indexChanged, this, &MainWindow::updateEditActions);
    connect(stack, &QUndoStack::cleanChanged, this, [this] {
        updateChartTab();
        updateTitle();
        updateEditActions();
    });
    return m_chart;
}

bool MainWindow::openChart(const QString &path)
{
    const QString abs = QFileInfo(path).absoluteFilePath();
    if (m_chart && sameFile(abs, chartPath())) {   // already open: show it, keep its edits
        m_tabs->setCurrentWidget(m_chart);
        return true;
    }
    if (m_chart && !maybeSaveChart(tr("opening %1").arg(QFileInfo(abs).fileName())))
        return false;
    QByteArray bytes;
    QString error;
    DocumentFile probe;   // read first: a file that cannot be opened leaves the open chart alone
    if (!probe.open(abs, &bytes, &error)) {
        m_warn(tr("Open statechart"), error);
        return false;
    }
    const bool hadEditor = m_chart != nullptr;
    ks::editor::ChartEditor *editor = ensureChartEditor();
    if (!editor->loadBytes(bytes, abs, &error)) {
        m_warn(tr("Open statechart"), tr("%1 could not be opened:\n%2").arg(abs, error));
        if (!hadEditor) {
            m_tabs->removeTab(m_tabs->indexOf(m_chart));
            delete m_chart;
            m_chart = nullptr;
        }
        return false;
    }
    if (hadEditor && !m_chartFile->hasFile())
        m_chartFile->discardRecovery();   // the untitled chart was saved or discarded just now
    m_chartFile->open(abs, &bytes, nullptr);
    QByteArray recovered;
    if (m_chartFile->hasRecovery(&recovered)) {
        QString recoverError;
        if (m_ask(tr("Recover unsaved changes"),
                  tr("%1 has unsaved changes from a previous session (Kobuki Studio was closed "
                     "without saving, or crashed). Restore them?")
                      .arg(QFileInfo(abs).fileName())) &&
            editor->loadBytes(recovered, abs, &recoverError)) {
            editor->document()->markUnsaved();
            m_console->appendLine(tr("Restored unsaved changes of %1").arg(abs), ConsolePanel::Kind::Event);
        } else {
            if (!recoverError.isEmpty())
                m_warn(tr("Recover unsaved changes"), tr("The recovery file of %1 is damaged and was not used:\n%2")
                                                          .arg(abs, recoverError));
            m_chartFile->discardRecovery();
        }
    }
    addRecentFile(abs);
    m_importedFrom.clear();
    m_tabs->setCurrentWidget(m_chart);
    updateChartTab();
    updateTitle();
    updateEditActions();
    m_console->appendLine(tr("Opened statechart %1; Build & Run (F5) generates its C and runs it.").arg(abs),
                          ConsolePanel::Kind::Event);
    return true;
}

bool MainWindow::newChart()
{
    if (m_chart && !maybeSaveChart(tr("starting a new statechart")))
        return false;
    const bool hadEditor = m_chart != nullptr;
    ks::editor::ChartEditor *editor = ensureChartEditor();
    if (hadEditor && !m_chartFile->hasFile())
        m_chartFile->discardRecovery();   // the untitled chart was saved or discarded just now
    m_chartFile->close();
    m_importedFrom.clear();
    editor->newChart();
    m_tabs->setCurrentWidget(m_chart);
    updateChartTab();
    updateTitle();
    updateEditActions();
    return true;
}

bool MainWindow::newChartFromTemplate()
{
    if (!m_workspace->isOpen()) {
        m_warn(tr("New statechart"), tr("Open or create a workspace first (File menu)."));
        return false;
    }
    const QString target = QDir(m_workspace->folder()).filePath(QStringLiteral("controller.scxml"));
    if (!QFileInfo::exists(target)) {
        const QString source = QDir(QString::fromStdString(ks::sim::resourcesDir()))
                                   .filePath(QStringLiteral("charts/template.scxml"));
        if (!QFile::copy(source, target)) {
            m_warn(tr("New statechart"), tr("Could not copy %1 to %2.").arg(source, target));
            return false;
        }
        QFile::setPermissions(target, QFile::permissions(target) | QFile::WriteOwner);
    }
    return openChart(target);
}

bool MainWindow::saveChart()
{
    if (!m_chart)
        return false;
    if (chartPath().isEmpty()) {
        onSaveChartAsAction();
        return !chartPath().isEmpty() && !chartModified();
    }
    if (m_chartFile->diskDiffers() &&
        !m_ask(tr("Overwrite changes on disk?"),
               tr("%1 was changed by another program since it was opened. Overwrite those changes "
                  "with the chart in the editor?")
                   .arg(chartPath())))
        return false;
    return saveChartAs(chartPath());
}

bool MainWindow::saveChartAs(const QString &path)
{
    if (!m_chart)
        return false;
    const QString abs = QFileInfo(path).absoluteFilePath();
    const bool renamed = !sameFile(abs, chartPath());
    QString error;
    auto *doc = m_chart->document();
    if (!m_chartFile->save(ks::editor::serializeChart(doc->chart(), doc->layout()), &error, abs)) {
        m_warn(tr("Save statechart"), error);
        return false;
    }
    doc->markSaved(abs);
    if (renamed)
        addRecentFile(abs);
    statusBar()->showMessage(tr("Saved %1").arg(QDir::toNativeSeparators(abs)), 3000);
    updateChartTab();
    updateTitle();
    updateEditActions();
    return true;
}

bool MainWindow::revertChart()
{
    if (!m_chart || chartPath().isEmpty() || !chartModified())
        return false;
    if (!m_ask(tr("Revert statechart"),
               tr("Drop the unsaved edits of %1 and reload it from disk?").arg(QFileInfo(chartPath()).fileName())))
        return false;
    QByteArray bytes;
    QString error;
    if (!m_chartFile->reload(&bytes, &error) || !m_chart->loadBytes(bytes, chartPath(), &error)) {
        m_warn(tr("Revert statechart"), error);
        return false;
    }
    m_chartFile->discardRecovery();
    m_console->appendLine(tr("Reverted %1 to the file on disk").arg(chartPath()), ConsolePanel::Kind::Event);
    return true;
}

bool MainWindow::chartModified() const
{
    return m_chart && m_chart->document()->isModified();
}

QString MainWindow::chartPath() const
{
    return m_chart && m_chartFile ? m_chartFile->path() : QString();
}

bool MainWindow::maybeSaveChart(const QString &action)
{
    return confirmUnsaved({m_chartDocument.get()}, action);
}

void MainWindow::autosaveChart()
{
    if (!m_chart)
        return;
    auto *doc = m_chart->document();
    if (doc->isModified())
        m_chartFile->autosave(ks::editor::serializeChart(doc->chart(), doc->layout()));
    else
        m_chartFile->discardRecovery();   // undone back to the file: nothing to recover
}

bool MainWindow::offerUntitledChartRecovery()
{
    const QString sidecar = untitledChartRecoveryPath();
    QByteArray bytes;
    QString error;
    if (!QFileInfo::exists(sidecar) || !readFileBytes(sidecar, &bytes, &error))
        return false;
    if (!m_ask(tr("Recover unsaved statechart"),
               tr("An untitled statechart was not saved in a previous session (Kobuki Studio was "
                  "closed without saving, or crashed). Restore it?"))) {
        QFile::remove(sidecar);
        return false;
    }
    if (m_chart && !maybeSaveChart(tr("recovering the untitled statechart")))
        return false;
    ks::editor::ChartEditor *editor = ensureChartEditor();
    m_chartFile->close();
    if (!editor->loadBytes(bytes, QString(), &error)) {
        m_warn(tr("Recover unsaved statechart"), tr("The recovery file %1 is damaged:\n%2").arg(sidecar, error));
        return false;
    }
    editor->document()->markUnsaved();
    m_tabs->setCurrentWidget(m_chart);
    updateChartTab();
    updateTitle();
    updateEditActions();
    return true;
}

void MainWindow::updateChartTab()
{
    if (!m_chart)
        return;
    const QString name = chartPath().isEmpty() ? tr("untitled") : QFileInfo(chartPath()).fileName();
    const int index = m_tabs->indexOf(m_chart);
    m_tabs->setTabText(index, tr("Statechart: %1%2").arg(name, chartModified() ? QStringLiteral("*") : QString()));
    m_tabs->setTabToolTip(index, chartPath().isEmpty() ? tr("Not saved yet (Ctrl+S)")
                                                       : QDir::toNativeSeparators(chartPath()));
}

void MainWindow::onChartChangedOnDisk(const QString &path)
{
    if (m_chartReloadPromptOpen || !m_chart)
        return;
    QByteArray onDisk;
    readFileBytes(path, &onDisk, nullptr);
    if (chartModified() && onDisk == m_chartDeclinedDisk)
        return;   // the same change again (one write can notify twice): asked already
    m_chartReloadPromptOpen = true;
    // A clean chart follows its file; edits are only dropped when the student says so.
    const bool reload =
        !chartModified() ||
        m_ask(tr("File changed on disk"),
              tr("%1 was changed by another program. Reload it and lose your unsaved edits?").arg(path));
    if (reload) {
        QByteArray bytes;
        QString error;
        if (m_chartFile->reload(&bytes, &error) && m_chart->loadBytes(bytes, chartPath(), &error))
            m_console->appendLine(tr("Reloaded %1 (changed on disk)").arg(path), ConsolePanel::Kind::Event);
        else
            m_warn(tr("Reload statechart"), tr("%1 could not be reloaded:\n%2").arg(path, error));
    } else {
        m_chartDeclinedDisk = onDisk;
    }
    m_chartReloadPromptOpen = false;
    updateChartTab();
    updateTitle();
}

void MainWindow::onOpenChartAction()
{
    const QString dir = chartPath().isEmpty() ? m_workspace->folder() : QFileInfo(chartPath()).absolutePath();
    const QString path = QFileDialog::getOpenFileName(this, tr("Open statechart"), dir, chartFilter());
    if (!path.isEmpty())
        openChart(path);
}

void MainWindow::onSaveChartAsAction()
{
    QString suggested = chartPath();
    if (suggested.isEmpty() && !m_importedFrom.isEmpty()) {
        const QFileInfo c(m_importedFrom);
        suggested = c.absoluteDir().filePath(c.completeBaseName() + QStringLiteral(".scxml"));
    } else if (suggested.isEmpty()) {
        const QString dir = m_workspace->isOpen()
                                ? m_workspace->folder()
                                : QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
        suggested = QDir(dir).filePath(QStringLiteral("controller.scxml"));
    }
    const QString path = m_chooseSaveFile(tr("Save statechart as"), suggested, chartFilter());
    if (path.isEmpty())
        return;
    saveChartAs(path.endsWith(QLatin1String(".scxml"), Qt::CaseInsensitive) ? path
                                                                             : path + QStringLiteral(".scxml"));
}

bool MainWindow::importC(const QString &cPath)
{
    // The same import as `codegen --import` (reads the file; a refusal names file:line and why).
    const ks::codegen::ImportResult result = ks::codegen::importCFile(cPath);
    if (!result.ok) {
        QStringList lines;
        for (const auto &d : result.diagnostics)
            lines << d.format();
        m_warn(tr("Import C"), tr("%1 was not imported:\n%2").arg(QDir::toNativeSeparators(cPath), lines.join('\n')));
        return false;
    }
    if (m_chart && !maybeSaveChart(tr("importing %1").arg(QFileInfo(cPath).fileName())))
        return false;
    const bool hadEditor = m_chart != nullptr;
    ks::editor::ChartEditor *editor = ensureChartEditor();
    if (hadEditor && !m_chartFile->hasFile())
        m_chartFile->discardRecovery();
    m_chartFile->close();
    QString error;
    // Without positions: the editor lays the imported chart out with Graphviz (chart_autolayout.h).
    if (!editor->loadBytes(ks::editor::serializeChart(result.chart, ks::editor::Layout{}), QString(), &error)) {
        m_warn(tr("Import C"), error);
        return false;
    }
    editor->document()->markUnsaved();   // a new chart: Save asks where it goes
    m_importedFrom = QFileInfo(cPath).absoluteFilePath();
    for (const auto &d : result.diagnostics)
        m_console->appendLine(d.format(), ConsolePanel::Kind::Event);
    m_console->appendLine(tr("Imported %1 as a new statechart; save it (Ctrl+S) to keep it.").arg(cPath),
                          ConsolePanel::Kind::Event);
    m_tabs->setCurrentWidget(m_chart);
    updateChartTab();
    updateTitle();
    updateEditActions();
    return true;
}

bool MainWindow::exportDiagram(const QString &path)
{
    QString error;
    if (!m_chart || !m_chart->exportImage(path, &error)) {
        m_warn(tr("Export diagram"), m_chart ? error : tr("Open a statechart first."));
        return false;
    }
    statusBar()->showMessage(tr("Exported %1").arg(QDir::toNativeSeparators(path)), 3000);
    return true;
}

void MainWindow::onImportCAction()
{
    const QString path = QFileDialog::getOpenFileName(this, tr("Import C as statechart"), m_workspace->folder(),
                                                      tr("C controllers (*.c)"));
    if (!path.isEmpty())
        importC(path);
}

void MainWindow::onExportDiagramAction()
{
    if (!m_chart) {
        m_warn(tr("Export diagram"), tr("Open a statechart first."));
        return;
    }
    const QString base = chartPath().isEmpty() ? QDir(m_workspace->folder()).filePath(QStringLiteral("statechart"))
                                               : QFileInfo(chartPath()).absolutePath() + QLatin1Char('/') +
                                                     QFileInfo(chartPath()).completeBaseName();
    QString path = m_chooseSaveFile(tr("Export diagram"), base + QStringLiteral(".png"),
                                    tr("PNG picture (*.png);;SVG drawing (*.svg)"));
    if (path.isEmpty())
        return;
    if (!path.endsWith(QLatin1String(".png"), Qt::CaseInsensitive) &&
        !path.endsWith(QLatin1String(".svg"), Qt::CaseInsensitive))
        path += QStringLiteral(".png");
    exportDiagram(path);
}

bool MainWindow::chartTabIsCurrent() const
{
    return m_chart && m_tabs->currentWidget() == m_chart;
}

// ---- the chart as the controller ----

QString MainWindow::generatedChartCPath() const
{
    if (chartPath().isEmpty())
        return {};
    return QDir(QFileInfo(chartPath()).absolutePath()).filePath(QStringLiteral("generated/kobukiNavigationStatechart.c"));
}

QString MainWindow::generateChartC(int period_ms)
{
    if (!saveChart())
        return {};
    // The generated C goes beside the chart, in generated/, never over a hand-written controller.
    const QString out = generatedChartCPath();
    QDir().mkpath(QFileInfo(out).absolutePath());
    QByteArray existing;
    if (readFileBytes(out, &existing, nullptr) && !existing.contains("generated by Kobuki Studio")) {
        m_warn(tr("Generate C"), tr("%1 was not generated by Kobuki Studio (it was edited or written by hand); "
                                    "it is left alone. Move it elsewhere to generate the chart's C there.")
                                     .arg(QDir::toNativeSeparators(out)));
        return {};
    }
    const int period = period_ms > 0 ? period_ms : simConfig().profile == KS_PROFILE_CYBERSIM ? 50 : 80;
    std::string genError;
    if (!ks::codegen::chartToC(chartPath().toStdString(), out.toStdString(), &genError, period)) {
        m_console->appendLine(tr("The statechart has errors; nothing was run:"), ConsolePanel::Kind::Error);
        for (const QString &line : QString::fromStdString(genError).split('\n'))
            if (!line.isEmpty())
                m_console->appendLine(line, ConsolePanel::Kind::Error);
        return {};
    }
    m_console->appendLine(tr("Generated %1 from the statechart").arg(out), ConsolePanel::Kind::Event);
    return out;
}

QString MainWindow::savedControllerSource(const QString &what, int period_ms)
{
    if (chartTabIsCurrent())
        return generateChartC(period_ms);
    if (!m_workspace->isOpen()) {
        m_warn(what, tr("Open a controller or a statechart, or create one from the template first (File menu)."));
        return {};
    }
    if (m_editor->isModified() && !save())
        return {};
    return m_workspace->controllerPath();
}

void MainWindow::buildAndRunChart()
{
    const QString out = generateChartC();
    if (out.isEmpty())
        return;
    setWorldEditMode(false);
    m_diagnostics->setDiagnostics({});
    m_run->buildAndRun(out, m_worldDoc->world(), simConfig());
    updateRunActions();
}

} // namespace ks::app
