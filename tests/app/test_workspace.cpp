// test_workspace.cpp - workspace flows: template, atomic save, autosave + crash recovery, changes on disk.
#include "gui_test_support.h"

#include "code/code_editor.h"
#include "gui/main_window.h"
#include "gui/workspace.h"

#include <gtest/gtest.h>

#include <QDir>
#include <QFileInfo>
#include <QTemporaryDir>

using namespace ks::app;
using ks::app::test::readText;
using ks::app::test::waitFor;
using ks::app::test::writeText;

namespace {

struct Prompt {
    QStringList titles;
    bool answer = true;
};

std::unique_ptr<MainWindow> makeWindow(Prompt &prompt)
{
    ks::app::test::ensureApp();
    MainWindowOptions options;
    options.restoreSession = false;
    options.autosaveInterval_ms = 60000;
    auto w = std::make_unique<MainWindow>(options);
    w->setAsker([&prompt](const QString &title, const QString &) {
        prompt.titles << title;
        return prompt.answer;
    });
    w->setWarner([](const QString &title, const QString &message) {
        ADD_FAILURE() << "unexpected error dialog '" << title.toStdString() << "': " << message.toStdString();
    });
    return w;
}

} // namespace

TEST(Workspace, NewFromTemplateOpensTheCourseTemplateInTheEditor)
{
    QTemporaryDir dir;
    Prompt prompt;
    auto w = makeWindow(prompt);
    ASSERT_TRUE(w->newFromTemplate(dir.filePath("ws"))) << "creating a workspace from the template failed";
    const QString file = QDir(dir.filePath("ws")).filePath(Workspace::controllerFileName());
    EXPECT_TRUE(QFileInfo::exists(file)) << "the template was not copied into the workspace";
    EXPECT_TRUE(QFileInfo(dir.filePath("ws/worlds")).isDir()) << "the workspace has no worlds/ folder";
    EXPECT_TRUE(w->editor()->text().contains("void KobukiNavigationStatechart("))
        << "the editor does not show the template's controller function";
    EXPECT_FALSE(w->editor()->isModified()) << "a freshly opened template counts as modified";
    w->setWarner([](const QString &, const QString &) {});
    EXPECT_FALSE(w->newFromTemplate(dir.filePath("ws")))
        << "creating a workspace over an existing controller must refuse, not overwrite it";
}

TEST(Workspace, SaveIsAtomicAndRemovesTheAutosaveSidecar)
{
    QTemporaryDir dir;
    Prompt prompt;
    auto w = makeWindow(prompt);
    ASSERT_TRUE(w->newFromTemplate(dir.path()));
    const QString file = w->workspace()->controllerPath();
    w->editor()->append("\n/* edited */\n");
    w->autosaveNow();
    const QString sidecar = Workspace::autosavePath(file);
    ASSERT_TRUE(QFileInfo::exists(sidecar)) << "autosave did not write the sidecar file " << sidecar.toStdString();
    EXPECT_FALSE(readText(file).contains("/* edited */")) << "autosave overwrote the real file";
    ASSERT_TRUE(w->save());
    EXPECT_TRUE(readText(file).contains("/* edited */")) << "Save did not write the editor's text";
    EXPECT_FALSE(QFileInfo::exists(sidecar)) << "the sidecar survived a successful save";
    const QStringList leftovers = QDir(dir.path()).entryList({"*.c*"}, QDir::Files | QDir::Hidden);
    EXPECT_EQ(leftovers, QStringList{Workspace::controllerFileName()})
        << "saving left temporary files: " << leftovers.join(", ").toStdString();
}

TEST(Workspace, UnsavedTextIsOfferedBackAfterACrash)
{
    QTemporaryDir dir;
    QString file;
    {
        Prompt prompt;
        auto w = makeWindow(prompt);
        ASSERT_TRUE(w->newFromTemplate(dir.path()));
        file = w->workspace()->controllerPath();
        w->editor()->append("\n/* work before the crash */\n");
        w->autosaveNow();
        // A crash: the window goes away without closeEvent, so nothing asks or cleans up.
        w->setAsker([](const QString &, const QString &) { return false; });
    }
    Prompt prompt;
    prompt.answer = true;
    auto again = makeWindow(prompt);
    ASSERT_TRUE(again->openController(file));
    EXPECT_TRUE(prompt.titles.contains(QObject::tr("Recover unsaved changes")))
        << "reopening after a crash did not offer the unsaved changes";
    EXPECT_TRUE(again->editor()->text().contains("/* work before the crash */"))
        << "the recovered text is not in the editor";
    EXPECT_TRUE(again->editor()->isModified()) << "recovered text must count as unsaved";
}

TEST(Workspace, AFileChangedOnDiskIsReloadedOnlyAfterAPrompt)
{
    QTemporaryDir dir;
    Prompt prompt;
    prompt.answer = true;
    auto w = makeWindow(prompt);
    ASSERT_TRUE(w->newFromTemplate(dir.path()));
    const QString file = w->workspace()->controllerPath();
    writeText(file, "/* changed by another editor */\n");
    ASSERT_TRUE(waitFor([&] { return !prompt.titles.isEmpty(); }, 5000))
        << "an outside change to the controller file was not noticed within 5 s";
    EXPECT_EQ(prompt.titles.first(), QObject::tr("File changed on disk"));
    EXPECT_TRUE(waitFor([&] { return w->editor()->text().contains("changed by another editor"); }, 2000))
        << "accepting the prompt did not reload the file";
}

TEST(Workspace, DecliningAReloadNeverOverwritesTheDiskSilently)
{
    QTemporaryDir dir;
    Prompt prompt;
    prompt.answer = false;
    auto w = makeWindow(prompt);
    ASSERT_TRUE(w->newFromTemplate(dir.path()));
    const QString file = w->workspace()->controllerPath();
    writeText(file, "/* theirs */\n");
    ASSERT_TRUE(waitFor([&] { return !prompt.titles.isEmpty(); }, 5000)) << "the outside change was not noticed";
    EXPECT_FALSE(w->editor()->text().contains("theirs")) << "the file was reloaded although the user declined";
    prompt.titles.clear();
    EXPECT_FALSE(w->save()) << "Save overwrote the outside change although the user declined";
    EXPECT_TRUE(prompt.titles.contains(QObject::tr("Overwrite changes on disk?")))
        << "saving over an outside change did not ask first";
    EXPECT_EQ(readText(file), QString("/* theirs */\n")) << "the outside change was overwritten";
}
