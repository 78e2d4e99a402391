// main_window_files.cpp - workspace files: new/open/save, recovery, changes on disk, recent files, worlds.
#include "gui/main_window.h"

#include "gui/robot_log_view.h"

#include "code/code_editor.h"
#include "gui/console_panel.h"
#include "gui/debug_controller.h"
#include "gui/diagnostics_panel.h"
#include "gui/sensor_panel.h"
#include "gui/sim_view.h"
#include "gui/workspace.h"
#include "gui/world_document.h"

#include <algorithm>

#include <QComboBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QUndoStack>
#include <QJsonArray>
#include <QJsonObject>
#include <QMenu>
#include <QRegularExpression>
#include <QSettings>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>

namespace ks::app {
namespace {
constexpr int kMaxRecent = 8;
constexpr int kWorldKeyRole = Qt::UserRole + 1;   // world chooser: bundled name or file path
} // namespace

void MainWindow::updateTitle()
{
    // The title names the document of the current tab: the controller or the statechart; without
    // a workspace, a world opened alone (`kobuki-studio WORLD.json`).
    const bool chart = chartTabIsCurrent();
    QString file = chart ? chartPath() : (m_workspace->isOpen() ? m_workspace->controllerPath() : QString());
    if (!chart && file.isEmpty()) {
        const QString world = m_worldBox ? m_worldBox->currentData(kWorldKeyRole).toString() : QString();
        if (QFileInfo(world).isAbsolute())
            file = world;
    }
    QString name = !file.isEmpty() ? QFileInfo(file).fileName()
                   : chart         ? tr("untitled statechart")
                                   : tr("no workspace");
    if (!file.isEmpty())
        name += QStringLiteral(" — %1").arg(QDir::toNativeSeparators(QFileInfo(file).absolutePath()));
    if (m_robotLog && m_robotLog->isOpen())
        name = tr("robot log %1 · %2").arg(QFileInfo(m_robotLog->path()).fileName(), name);
    setWindowTitle(tr("%1[*] - Kobuki Studio").arg(name));
    setWindowModified(chart ? chartModified() : m_editor->isModified());
}

bool MainWindow::newFromTemplate(const QString &folder)
{
    if (!confirmUnsaved(m_documents, tr("creating a new workspace")))
        return false;
    QString error;
    if (!m_workspace->createFromTemplate(folder, &error)) {
        m_warn(tr("New workspace"), error);
        return false;
    }
    return openController(QDir(folder).filePath(Workspace::controllerFileName()));
}

bool MainWindow::openController(const QString &path)
{
    if (m_workspace->isOpen() && QFileInfo(path).absoluteFilePath() != m_workspace->controllerPath() &&
        !confirmUnsaved(m_documents, tr("opening %1").arg(QFileInfo(path).fileName())))
        return false;
    QString text, error;
    if (!m_workspace->open(path, &text, &error)) {
        m_warn(tr("Open"), error);
        return false;
    }
    m_editor->setText(text);
    m_editor->setModified(false);
    m_editor->setMarkers({});
    m_diagnostics->setDiagnostics({});
    QString recovered;
    if (m_workspace->hasRecovery(&recovered)) {
        if (m_ask(tr("Recover unsaved changes"),
                  tr("%1 has unsaved changes from a previous session (Kobuki Studio was closed "
                     "without saving, or crashed). Restore them?")
                      .arg(QFileInfo(path).fileName()))) {
            m_editor->setText(recovered);
            m_editor->setModified(true);
            m_console->appendLine(tr("Restored unsaved changes of %1").arg(path), ConsolePanel::Kind::Event);
        } else {
            m_workspace->discardRecovery();
        }
    }
    addRecentFile(m_workspace->controllerPath());
    loadWorkspaceSettings();
    m_sensors->setStateNames(stateNamesFromSource());
    updateTitle();
    statusBar()->showMessage(tr("Opened %1").arg(QDir::toNativeSeparators(path)), 4000);
    return true;
}

void MainWindow::loadWorkspaceSettings()
{
    if (m_tests)
        reloadTests();   // the new workspace's scenario files
    const QJsonObject s = m_workspace->settings();
    // The workspace's own worlds (worlds/*.json) join the bundled ones in the chooser.
    const QDir worlds(m_workspace->worldsFolder());
    for (const QFileInfo &fi : worlds.entryInfoList({QStringLiteral("*.json")}, QDir::Files)) {
        if (m_worldBox->findData(fi.absoluteFilePath(), kWorldKeyRole) < 0) {
            m_worldBox->addItem(tr("%1 (workspace)").arg(fi.completeBaseName()), fi.absoluteFilePath());
            m_worldBox->setItemData(m_worldBox->count() - 1, fi.absoluteFilePath(), kWorldKeyRole);
        }
    }
    if (s.contains(QStringLiteral("world")))
        selectWorld(s.value(QStringLiteral("world")).toString());
    const int profile = m_profileBox->findText(s.value(QStringLiteral("profile")).toString());
    if (profile >= 0)
        m_profileBox->setCurrentIndex(profile);
    if (s.contains(QStringLiteral("seed")))
        m_seedBox->setValue(s.value(QStringLiteral("seed")).toInt());
    // Breakpoints belong to the workspace: the ones of the previous workspace go.
    m_restoringBreakpoints = true;
    m_debug->restore(s.value(QStringLiteral("breakpoints")).toArray());
    for (int line : m_editor->breakpoints())
        m_editor->toggleBreakpoint(line);
    for (const QJsonValue &line : s.value(QStringLiteral("lineBreakpoints")).toArray())
        if (line.toInt() > 0 && !m_editor->breakpoints().contains(line.toInt()))
            m_editor->toggleBreakpoint(line.toInt());
    m_restoringBreakpoints = false;
}

void MainWindow::storeBreakpoints()
{
    if (m_restoringBreakpoints || !m_workspace->isOpen())
        return;
    const QJsonArray conditions = m_debug->toJson();
    QList<int> lines = m_editor->breakpoints().values();
    std::sort(lines.begin(), lines.end());
    QJsonArray lineArray;
    for (int line : lines)
        lineArray.append(line);
    // Hit counts also signal a change: write only when what is stored differs.
    const QJsonObject s = m_workspace->settings();
    if (s.value(QStringLiteral("breakpoints")).toArray() != conditions)
        m_workspace->setSetting(QStringLiteral("breakpoints"), conditions);
    if (s.value(QStringLiteral("lineBreakpoints")).toArray() != lineArray)
        m_workspace->setSetting(QStringLiteral("lineBreakpoints"), lineArray);
}

bool MainWindow::save()
{
    if (!m_workspace->isOpen()) {
        onSaveAsAction();
        return m_workspace->isOpen() && !m_editor->isModified();
    }
    if (m_workspace->diskDiffers() &&
        !m_ask(tr("Overwrite changes on disk?"),
               tr("%1 was changed by another program since it was opened. Overwrite those changes "
                  "with the text in the editor?")
                   .arg(m_workspace->controllerPath())))
        return false;
    QString error;
    if (!m_workspace->save(m_editor->text(), &error)) {
        m_warn(tr("Save"), error);
        return false;
    }
    m_editor->setModified(false);
    m_sensors->setStateNames(stateNamesFromSource());
    statusBar()->showMessage(tr("Saved %1").arg(QDir::toNativeSeparators(m_workspace->controllerPath())), 3000);
    updateTitle();
    return true;
}

bool MainWindow::saveAs(const QString &path)
{
    QString error;
    if (!m_workspace->save(m_editor->text(), &error, path)) {
        m_warn(tr("Save as"), error);
        return false;
    }
    m_editor->setModified(false);
    addRecentFile(m_workspace->controllerPath());
    updateTitle();
    return true;
}

void MainWindow::autosaveNow()
{
    if (m_workspace->isOpen() && m_editor->isModified())
        m_workspace->autosave(m_editor->text());
    autosaveChart();
}

void MainWindow::createDocuments()
{
    m_codeDocument = std::make_unique<FunctionDocument>(
        [this] { return QFileInfo(m_workspace->controllerPath()).fileName(); },
        [this] { return m_workspace->isOpen() && m_editor->isModified(); },
        [this](QString *) { return save(); },   // save() shows its own errors
        [this] {
            m_workspace->discardRecovery();
            m_editor->setModified(false);
        });
    m_worldDocument = std::make_unique<FunctionDocument>(
        [this] {
            const auto &w = m_worldDoc->world();
            return tr("the world \"%1\"").arg(QString::fromStdString(w.title.empty() ? w.name : w.title));
        },
        [this] { return m_worldDoc->isModified(); }, [this](QString *error) { return saveWorldDocument(error); },
        [this] {
            // Back to the world as it is on disk (the chooser's entry), without its edits.
            const int i = m_worldBox->currentIndex();
            if (i < 0 || !loadWorldAt(i, m_worldBox->itemData(i, kWorldKeyRole).toString()))
                m_worldDoc->undoStack()->setClean();
        });
    addDocument(m_codeDocument.get());
    addDocument(m_worldDocument.get());
}

void MainWindow::addDocument(Document *document)
{
    if (document && !m_documents.contains(document))
        m_documents.append(document);
}

void MainWindow::removeDocument(Document *document)
{
    m_documents.removeAll(document);
}

bool MainWindow::confirmUnsaved(const QList<Document *> &documents, const QString &action)
{
    QList<Document *> dirty;
    QStringList names;
    for (Document *d : documents) {
        if (d->isDirty()) {
            dirty << d;
            names << d->documentName();
        }
    }
    if (dirty.isEmpty())
        return true;
    const QString list = names.size() == 1 ? names.first()
                                           : tr("%1 and %2").arg(names.mid(0, names.size() - 1).join(", "),
                                                                 names.last());
    const SaveChoice choice =
        m_choose(tr("Unsaved changes"), tr("Save the changes to %1 before %2?\nDiscard loses them; Cancel "
                                           "goes back to editing.")
                                            .arg(list, action));
    if (choice == SaveChoice::Cancel)
        return false;
    for (Document *d : dirty) {
        if (choice == SaveChoice::Discard) {
            d->discardChanges();
            continue;
        }
        QString error;
        if (!d->saveDocument(&error)) {
            if (!error.isEmpty())
                m_warn(tr("Save"), error);
            return false;   // nothing further happens, the edits are still there
        }
    }
    return true;
}

QString MainWindow::ownWorldFile() const
{
    const int i = m_worldBox->currentIndex();
    if (i < 0)
        return {};
    const QString path = m_worldBox->itemData(i).toString();
    const QString resources = QDir(QString::fromStdString(ks::sim::resourcesDir())).absolutePath();
    const QFileInfo fi(path);
    if (!fi.exists() || !fi.isWritable() || fi.absoluteFilePath().startsWith(resources + QLatin1Char('/')))
        return {};
    return fi.absoluteFilePath();
}

bool MainWindow::saveWorldDocument(QString *error)
{
    QString path = ownWorldFile();
    if (path.isEmpty() && m_workspace->isOpen()) {
        // A bundled world was edited: its copy goes into the workspace's worlds/ folder.
        QDir dir(m_workspace->worldsFolder());
        dir.mkpath(QStringLiteral("."));
        const QString base = QString::fromStdString(m_worldDoc->world().name.empty() ? "my-world"
                                                                                     : m_worldDoc->world().name);
        path = dir.filePath(base + QStringLiteral(".json"));
        for (int n = 2; QFileInfo::exists(path); ++n)
            path = dir.filePath(QStringLiteral("%1-%2.json").arg(base).arg(n));
    }
    if (path.isEmpty()) {
        path = QFileDialog::getSaveFileName(this, tr("Save world as"), QStringLiteral("my-world.json"),
                                            tr("World files (*.json)"));
        if (path.isEmpty()) {
            if (error)
                error->clear();   // the user cancelled the dialog
            return false;
        }
    }
    if (!saveWorldAs(path))
        return false;
    m_console->appendLine(tr("Saved the edited world to %1").arg(QDir::toNativeSeparators(path)),
                          ConsolePanel::Kind::Event);
    return true;
}

void MainWindow::onChangedOnDisk(const QString &path)
{
    if (m_reloadPromptOpen)
        return;
    m_reloadPromptOpen = true;
    const QString question =
        m_editor->isModified()
            ? tr("%1 was changed by another program. Reload it and lose your unsaved edits?").arg(path)
            : tr("%1 was changed by another program. Reload it?").arg(path);
    if (m_ask(tr("File changed on disk"), question)) {
        QString text, error;
        if (m_workspace->reload(&text, &error)) {
            int line = 0, index = 0;
            m_editor->getCursorPosition(&line, &index);
            m_editor->setText(text);
            m_editor->setModified(false);
            m_editor->setCursorPosition(line, index);
            m_console->appendLine(tr("Reloaded %1 (changed on disk)").arg(path), ConsolePanel::Kind::Event);
        } else {
            m_warn(tr("Reload"), error);
        }
    } else {
        // Keep the editor's text; it differs from the disk now, so it counts as unsaved.
        m_editor->setModified(true);
    }
    m_reloadPromptOpen = false;
    updateTitle();
}

QStringList MainWindow::recentFiles() const
{
    return QSettings().value(QStringLiteral("workspace/recent")).toStringList();
}

void MainWindow::addRecentFile(const QString &path)
{
    if (!m_options.restoreSession)
        return;
    QStringList recent = recentFiles();
    recent.removeAll(path);
    recent.prepend(path);
    while (recent.size() > kMaxRecent)
        recent.removeLast();
    QSettings().setValue(QStringLiteral("workspace/recent"), recent);
    rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu()
{
    m_recentMenu->clear();
    const QStringList recent = m_options.restoreSession ? recentFiles() : QStringList();
    for (const QString &path : recent)
        m_recentMenu->addAction(QDir::toNativeSeparators(path), this, [this, path] { openDocument(path); });
    m_recentMenu->setEnabled(!recent.isEmpty());
}

void MainWindow::onOpenAction()
{
    const QString path = QFileDialog::getOpenFileName(
        this, tr("Open"), m_workspace->folder(),
        tr("Controllers and statecharts (*.c *.scxml);;C controllers (*.c);;Statecharts (*.scxml);;Robot logs (*.kslog)"));
    if (!path.isEmpty())
        openDocument(path);
}

void MainWindow::onNewAction()
{
    const QString base = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
    const QString folder = QFileDialog::getExistingDirectory(
        this, tr("Folder for the new workspace (the template is copied into it)"), base);
    if (!folder.isEmpty())
        newFromTemplate(folder);
}

void MainWindow::onSaveAsAction()
{
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Save controller as"),
        m_workspace->isOpen() ? m_workspace->controllerPath() : Workspace::controllerFileName(),
        tr("C controllers (*.c)"));
    if (!path.isEmpty())
        saveAs(path);
}

bool MainWindow::selectWorld(const QString &nameOrPath)
{
    int index = m_worldBox->findData(nameOrPath, kWorldKeyRole);
    if (index < 0 && QFileInfo::exists(nameOrPath))
        return openWorldFile(nameOrPath);
    if (index < 0)
        return false;
    if (!confirmUnsaved({m_worldDocument.get()}, tr("loading the world %1").arg(m_worldBox->itemText(index)))) {
        m_worldBox->setCurrentIndex(m_worldBox->findData(m_worldKey, kWorldKeyRole));   // the chooser moved already
        return false;
    }
    return loadWorldAt(index, nameOrPath);
}

bool MainWindow::loadWorldAt(int index, const QString &key)
{
    ks::sim::Diagnostics diagnostics;
    auto world = ks::sim::loadWorld(m_worldBox->itemData(index).toString().toStdString(), diagnostics);
    if (!world) {
        m_diagnostics->setDiagnostics(diagnostics);
        m_console->appendLine(tr("Could not load the world %1: see Diagnostics").arg(key),
                              ConsolePanel::Kind::Error);
        return false;
    }
    m_worldBox->setCurrentIndex(index);
    m_worldKey = m_worldBox->itemData(index, kWorldKeyRole).toString();
    m_worldDoc->load(*world);
    m_simView->fitWorld();
    m_simView->clearTrail();
    m_simView->showStartPose();
    m_workspace->setSetting(QStringLiteral("world"), key);
    updateTitle();
    return true;
}

bool MainWindow::openWorldFile(const QString &path)
{
    const QString abs = QFileInfo(path).absoluteFilePath();
    if (m_worldBox->findData(abs, kWorldKeyRole) < 0) {
        ks::sim::Diagnostics diagnostics;
        if (!ks::sim::loadWorld(abs.toStdString(), diagnostics)) {
            m_diagnostics->setDiagnostics(diagnostics);
            m_warn(tr("Open world"), tr("%1 is not a valid world file; the Diagnostics list says where.").arg(abs));
            return false;
        }
        m_worldBox->addItem(QFileInfo(abs).completeBaseName(), abs);
        m_worldBox->setItemData(m_worldBox->count() - 1, abs, kWorldKeyRole);
    }
    return selectWorld(abs);
}

bool MainWindow::saveWorldAs(const QString &path)
{
    QString error;
    if (!m_worldDoc->saveAs(path, &error)) {
        m_warn(tr("Save world"), error);
        return false;
    }
    const QString abs = QFileInfo(path).absoluteFilePath();
    if (m_worldBox->findData(abs, kWorldKeyRole) < 0) {
        m_worldBox->addItem(QFileInfo(abs).completeBaseName(), abs);
        m_worldBox->setItemData(m_worldBox->count() - 1, abs, kWorldKeyRole);
    }
    m_worldBox->setCurrentIndex(m_worldBox->findData(abs, kWorldKeyRole));
    m_worldKey = abs;
    m_workspace->setSetting(QStringLiteral("world"), abs);
    statusBar()->showMessage(tr("Saved world %1").arg(QDir::toNativeSeparators(abs)), 3000);
    return true;
}

void MainWindow::onOpenWorldFile()
{
    const QString path = QFileDialog::getOpenFileName(this, tr("Open world"), m_workspace->worldsFolder(),
                                                      tr("World files (*.json)"));
    if (!path.isEmpty())
        openWorldFile(path);
}

void MainWindow::onSaveWorldAs()
{
    QString dir = m_workspace->isOpen() ? m_workspace->worldsFolder() : QString();
    if (!dir.isEmpty())
        QDir().mkpath(dir);
    const QString name = QString::fromStdString(m_worldDoc->world().name.empty() ? "my-world"
                                                                                 : m_worldDoc->world().name);
    const QString path = QFileDialog::getSaveFileName(this, tr("Save world as"),
                                                      QDir(dir).filePath(name + QStringLiteral(".json")),
                                                      tr("World files (*.json)"));
    if (!path.isEmpty())
        saveWorldAs(path);
}

QStringList MainWindow::stateNamesFromSource() const
{
    // The template's shape: the first `typedef enum { A = 0, B, ... } name;` lists the states.
    static const QRegularExpression enumRe(QStringLiteral("typedef\\s+enum\\s*\\w*\\s*\\{([^}]*)\\}"));
    static const QRegularExpression commentRe(QStringLiteral("/\\*.*?\\*/|//[^\\n]*"),
                                              QRegularExpression::DotMatchesEverythingOption);
    const auto m = enumRe.match(m_editor->text());
    if (!m.hasMatch())
        return {};
    QStringList names;
    QString body = m.captured(1);
    body.remove(commentRe);
    for (QString part : body.split(QLatin1Char(','), Qt::SkipEmptyParts)) {
        part = part.trimmed();
        if (part.isEmpty())
            continue;
        const int eq = part.indexOf(QLatin1Char('='));
        if (eq >= 0) {
            bool ok = false;
            const int value = part.mid(eq + 1).trimmed().toInt(&ok);
            if (!ok || value != names.size())
                return {};   // explicit, non-sequential values: do not guess
            part = part.left(eq).trimmed();
        }
        names << part;
    }
    return names;
}

} // namespace ks::app
