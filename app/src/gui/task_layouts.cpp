// task_layouts.cpp - one dock layout per task (Edit, Run, Debug, Grade), like Qt Creator's modes.
#include "task_layouts.h"

#include <QAction>
#include <QActionGroup>
#include <QDockWidget>
#include <QHBoxLayout>
#include <QMainWindow>
#include <QSettings>
#include <QToolButton>

namespace ks::app {

namespace {
constexpr TaskLayouts::Task kTasks[] = {TaskLayouts::Task::Edit, TaskLayouts::Task::Run, TaskLayouts::Task::Debug,
                                        TaskLayouts::Task::Grade};
constexpr int kStateVersion = 1;   ///< QMainWindow::saveState version of a task's layout
} // namespace

TaskLayouts::TaskLayouts(QMainWindow *window)
    : QObject(window), m_window(window), m_group(new QActionGroup(this))
{
    m_group->setExclusive(true);
    const QString tips[] = {
        tr("Edit: the editor or the statechart gets the space; the console and diagnostics stay below (Ctrl+1)"),
        tr("Run: the simulation, sensors, requirements and plots beside the editor (Ctrl+2)"),
        tr("Debug: the simulation, variables, states, breakpoints and the timeline (Ctrl+3)"),
        tr("Grade: the requirements and their lamps, the simulation and the timeline (Ctrl+4)")};
    for (Task task : kTasks) {
        auto *a = new QAction(title(task), this);
        a->setCheckable(true);
        a->setChecked(task == m_current);
        a->setShortcut(QKeySequence(Qt::CTRL | static_cast<Qt::Key>(Qt::Key_1 + index(task))));
        a->setToolTip(tips[index(task)]);
        a->setData(index(task));
        a->setObjectName(QStringLiteral("taskLayout_") + id(task));
        m_group->addAction(a);
        connect(a, &QAction::triggered, this, [this, task] { switchTo(task); });
    }
}

QString TaskLayouts::id(Task task)
{
    static const char *const ids[] = {"edit", "run", "debug", "grade"};
    return QLatin1String(ids[index(task)]);
}

QString TaskLayouts::title(Task task)
{
    switch (task) {
    case Task::Edit: return tr("Edit");
    case Task::Run: return tr("Run");
    case Task::Debug: return tr("Debug");
    case Task::Grade: return tr("Grade");
    }
    return {};
}

QAction *TaskLayouts::action(Task task) const
{
    return m_group->actions().value(index(task));
}

QWidget *TaskLayouts::createSwitcher(QWidget *parent) const
{
    auto *box = new QWidget(parent);
    box->setObjectName(QStringLiteral("taskSwitcher"));
    auto *layout = new QHBoxLayout(box);
    layout->setContentsMargins(0, 0, 4, 0);
    layout->setSpacing(0);
    for (Task task : kTasks) {
        auto *button = new QToolButton(box);
        button->setDefaultAction(action(task));
        button->setAutoRaise(true);
        button->setToolButtonStyle(Qt::ToolButtonTextOnly);
        layout->addWidget(button);
    }
    return box;
}

void TaskLayouts::captureBase()
{
    m_base = m_window->saveState(kStateVersion);
}

void TaskLayouts::applyPreset(Task task)
{
    if (!m_base.isEmpty())
        m_window->restoreState(m_base, kStateVersion);
    const Preset &p = m_presets[index(task)];
    for (QDockWidget *d : m_window->findChildren<QDockWidget *>(Qt::FindDirectChildrenOnly))
        d->setVisible(p.docks.contains(d->objectName()));
    for (const QString &name : p.raised)
        if (auto *d = m_window->findChild<QDockWidget *>(name, Qt::FindDirectChildrenOnly); d && d->isVisible())
            d->raise();
    if (m_sizer)
        m_sizer(task);
}

void TaskLayouts::markCurrent()
{
    if (QAction *a = action(m_current); a && !a->isChecked())
        a->setChecked(true);
}

void TaskLayouts::switchTo(Task task)
{
    if (task == m_current) {
        markCurrent();
        return;
    }
    m_states[index(m_current)] = m_window->saveState(kStateVersion);
    m_current = task;
    const QByteArray &saved = m_states[index(task)];
    if (saved.isEmpty() || !m_window->restoreState(saved, kStateVersion))
        applyPreset(task);
    markCurrent();
    emit taskChanged(task);
}

void TaskLayouts::follow(Task task)
{
    if (m_automatic)
        switchTo(task);
}

void TaskLayouts::resetCurrent()
{
    m_states[index(m_current)].clear();
    applyPreset(m_current);
    markCurrent();
}

void TaskLayouts::setAutomatic(bool on)
{
    m_automatic = on;
}

bool TaskLayouts::restore()
{
    QSettings s;
    s.beginGroup(QStringLiteral("layout"));
    m_automatic = s.value(QStringLiteral("automatic"), true).toBool();
    for (Task task : kTasks)
        m_states[index(task)] = s.value(id(task)).toByteArray();
    const QString current = s.value(QStringLiteral("current")).toString();
    s.endGroup();
    for (Task task : kTasks)
        if (id(task) == current)
            m_current = task;
    markCurrent();
    const QByteArray &saved = m_states[index(m_current)];
    return !saved.isEmpty() && m_window->restoreState(saved, kStateVersion);
}

void TaskLayouts::save()
{
    m_states[index(m_current)] = m_window->saveState(kStateVersion);
    QSettings s;
    s.beginGroup(QStringLiteral("layout"));
    s.setValue(QStringLiteral("automatic"), m_automatic);
    s.setValue(QStringLiteral("current"), id(m_current));
    for (Task task : kTasks)
        s.setValue(id(task), m_states[index(task)]);
    s.endGroup();
}

} // namespace ks::app
