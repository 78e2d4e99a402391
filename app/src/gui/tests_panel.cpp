// tests_panel.cpp - scenario files as tree rows (their expectations as children, a failure's
// moment in its row), Run all / Reload, a context menu to run one, and the coverage line.
#include "gui/tests_panel.h"

#include <QDir>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMenu>
#include <QPushButton>
#include <QTreeWidget>
#include <QVBoxLayout>

namespace ks::app {
namespace {

constexpr int kPathRole = Qt::UserRole;
constexpr int kStepRole = Qt::UserRole + 1;   // -1 = the file row

const QColor kPass(40, 140, 60);
const QColor kFail(200, 40, 40);
const QColor kGrey(120, 120, 120);

QString fileVerdict(const TestFileRow &f)
{
    switch (f.status) {
    case TestFileRow::Status::NotRun: return TestsPanel::tr("not run");
    case TestFileRow::Status::Running: return TestsPanel::tr("running ...");
    case TestFileRow::Status::Passed: return TestsPanel::tr("PASS");
    case TestFileRow::Status::Failed: return TestsPanel::tr("FAIL");
    case TestFileRow::Status::Error: return TestsPanel::tr("error");
    }
    return {};
}

QColor fileColour(TestFileRow::Status s)
{
    return s == TestFileRow::Status::Passed ? kPass
           : s == TestFileRow::Status::Failed || s == TestFileRow::Status::Error ? kFail
                                                                                 : kGrey;
}

QString expectationVerdict(const TestExpectationRow &e)
{
    switch (e.status) {
    case TestExpectationRow::Status::NotRun: return TestsPanel::tr("not run");
    case TestExpectationRow::Status::Passed: return TestsPanel::tr("ok: %1").arg(e.message);
    case TestExpectationRow::Status::Skipped: return TestsPanel::tr("not checked: %1").arg(e.message);
    case TestExpectationRow::Status::Failed:
        if (e.failTime_s < 0)
            return TestsPanel::tr("FAIL: %1").arg(e.message);
        return TestsPanel::tr("FAIL at t = %1 s, state %2%3: %4")
            .arg(e.failTime_s, 0, 'f', 2)
            .arg(e.state, e.values.isEmpty() ? QString() : QStringLiteral(" (") + e.values + QStringLiteral(")"),
                 e.message);
    }
    return {};
}

} // namespace

TestsPanel::TestsPanel(QWidget *parent) : QWidget(parent)
{
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    m_notice = new QLabel(this);
    m_notice->setWordWrap(true);
    m_notice->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_notice->setFrameShape(QFrame::StyledPanel);
    m_notice->hide();
    layout->addWidget(m_notice);
    m_tree = new QTreeWidget(this);
    m_tree->setColumnCount(2);
    m_tree->setHeaderLabels({tr("Scenario"), tr("Result")});
    m_tree->setExpandsOnDoubleClick(false);   // a double-click opens the failing moment instead
    m_tree->header()->setSectionResizeMode(0, QHeaderView::Interactive);
    m_tree->header()->setStretchLastSection(true);
    m_tree->setColumnWidth(0, 200);
    m_tree->setTextElideMode(Qt::ElideRight);
    m_tree->setContextMenuPolicy(Qt::CustomContextMenu);
    m_tree->setToolTip(tr("Double-click a failed expectation to open the scenario at its failing moment; "
                          "right-click a scenario to run it alone"));
    layout->addWidget(m_tree, 1);
    m_coverage = new QLabel(this);
    m_coverage->setWordWrap(true);
    m_coverage->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_coverage->hide();
    layout->addWidget(m_coverage);
    auto *buttons = new QHBoxLayout;
    m_runAll = new QPushButton(tr("Run all"), this);
    m_reload = new QPushButton(tr("Reload"), this);
    m_reload->setToolTip(tr("Read the scenario files again (after editing or adding one)"));
    buttons->addWidget(m_runAll);
    buttons->addWidget(m_reload);
    buttons->addStretch(1);
    layout->addLayout(buttons);
    setRunAvailable(true);
    connect(m_runAll, &QPushButton::clicked, this, &TestsPanel::runAllRequested);
    connect(m_reload, &QPushButton::clicked, this, &TestsPanel::reloadRequested);
    connect(m_tree, &QTreeWidget::itemActivated, this, [this](QTreeWidgetItem *item, int) { onActivated(item); });
    connect(m_tree, &QWidget::customContextMenuRequested, this, &TestsPanel::showContextMenu);
}

void TestsPanel::setRunAvailable(bool available, const QString &why)
{
    m_runAll->setEnabled(available);
    m_runAll->setToolTip(available ? tr("Run every scenario in the list against the controller (Ctrl+F6)") : why);
}

void TestsPanel::setCoverage(const QString &text)
{
    m_coverage->setText(text);
    m_coverage->setVisible(!text.isEmpty());
}

QString TestsPanel::coverage() const
{
    return m_coverage->text();
}

void TestsPanel::setNotice(const QString &text)
{
    m_notice->setText(text);
    m_notice->setVisible(!text.isEmpty());
}

QString TestsPanel::notice() const
{
    return m_notice->text();
}

void TestsPanel::setFiles(const QList<TestFileRow> &files)
{
    m_files = files;
    rebuild();
}

void TestsPanel::setFile(const TestFileRow &file)
{
    for (int i = 0; i < m_files.size(); ++i) {
        if (m_files[i].path != file.path)
            continue;
        m_files[i] = file;
        if (QTreeWidgetItem *item = itemFor(file.path)) {
            fillFile(item, file);
            return;
        }
    }
    m_files.push_back(file);
    rebuild();
}

void TestsPanel::rebuild()
{
    m_tree->clear();
    if (m_files.isEmpty()) {
        auto *empty = new QTreeWidgetItem(m_tree, {tr("No scenario files"),
                                                  tr("Add a *.scenario.json to the workspace (docs/scenarios.md)")});
        empty->setForeground(0, kGrey);
        empty->setData(0, kStepRole, -2);
        return;
    }
    for (const TestFileRow &f : m_files) {
        auto *item = new QTreeWidgetItem(m_tree);
        fillFile(item, f);
    }
}

void TestsPanel::fillFile(QTreeWidgetItem *item, const TestFileRow &f)
{
    qDeleteAll(item->takeChildren());
    item->setText(0, f.bundled ? tr("%1 (bundled)").arg(f.name) : f.name);
    item->setData(0, kPathRole, f.path);
    item->setData(0, kStepRole, -1);
    QString verdict = fileVerdict(f);
    if (!f.summary.isEmpty())
        verdict += QStringLiteral(": ") + f.summary;
    item->setText(1, verdict);
    item->setForeground(1, fileColour(f.status));
    item->setToolTip(0, (f.title.isEmpty() ? QString() : f.title + QStringLiteral("\n")) + QDir::toNativeSeparators(f.path));
    item->setToolTip(1, verdict);
    if (!f.error.isEmpty()) {
        // The loader's messages, one row each, so file:line:field reads whole.
        for (const QString &line : f.error.split(QLatin1Char('\n'), Qt::SkipEmptyParts)) {
            auto *child = new QTreeWidgetItem(item, {tr("error"), line});
            child->setForeground(0, kFail);
            child->setForeground(1, kFail);
            child->setToolTip(1, line);
            child->setData(0, kPathRole, f.path);
            child->setData(0, kStepRole, -2);
        }
        item->setExpanded(true);
    }
    for (const TestExpectationRow &e : f.expectations) {
        auto *child = new QTreeWidgetItem(item, {e.id, expectationVerdict(e)});
        child->setData(0, kPathRole, f.path);
        child->setData(0, kStepRole, e.step);
        const QColor c = e.status == TestExpectationRow::Status::Passed ? kPass
                         : e.status == TestExpectationRow::Status::NotRun ? kGrey
                                                                          : kFail;
        child->setForeground(0, c);
        child->setForeground(1, c);
        child->setToolTip(0, tr("%1 (line %2)").arg(e.does).arg(e.line));
        child->setToolTip(1, e.status == TestExpectationRow::Status::Failed
                                 ? expectationVerdict(e) + QStringLiteral("\n") +
                                       tr("Double-click to open the scenario at this moment")
                                 : expectationVerdict(e));
    }
    if (f.status == TestFileRow::Status::Failed || f.status == TestFileRow::Status::Error)
        item->setExpanded(true);
}

QTreeWidgetItem *TestsPanel::itemFor(const QString &path, int step) const
{
    for (int i = 0; i < m_tree->topLevelItemCount(); ++i) {
        QTreeWidgetItem *top = m_tree->topLevelItem(i);
        if (top->data(0, kPathRole).toString() != path)
            continue;
        if (step < 0)
            return top;
        for (int c = 0; c < top->childCount(); ++c)
            if (top->child(c)->data(0, kStepRole).toInt() == step)
                return top->child(c);
    }
    return nullptr;
}

void TestsPanel::onActivated(QTreeWidgetItem *item)
{
    if (!item)
        return;
    const QString path = item->data(0, kPathRole).toString();
    const int step = item->data(0, kStepRole).toInt();
    if (path.isEmpty())
        return;
    if (step < 0) {
        if (step == -1 && m_runAll->isEnabled())
            emit runRequested(path);   // Enter or a double-click on a scenario runs it
        return;
    }
    for (const TestFileRow &f : m_files)
        if (f.path == path)
            for (const TestExpectationRow &e : f.expectations)
                if (e.step == step && e.status == TestExpectationRow::Status::Failed)
                    emit failureActivated(path, step);
}

void TestsPanel::showContextMenu(const QPoint &pos)
{
    QTreeWidgetItem *item = m_tree->itemAt(pos);
    const QString path = item ? item->data(0, kPathRole).toString() : QString();
    QMenu menu(this);
    if (!path.isEmpty()) {
        QAction *one = menu.addAction(tr("Run this scenario"), this, [this, path] { emit runRequested(path); });
        one->setEnabled(m_runAll->isEnabled());
    }
    QAction *all = menu.addAction(tr("Run all scenarios"), this, &TestsPanel::runAllRequested);
    all->setEnabled(m_runAll->isEnabled());
    menu.addAction(tr("Reload the list"), this, &TestsPanel::reloadRequested);
    menu.exec(m_tree->viewport()->mapToGlobal(pos));
}

} // namespace ks::app
