// requirements_panel.cpp - lamps as coloured tree rows; click -> lampActivated(time of the verdict).
#include "gui/requirements_panel.h"

#include <QHeaderView>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QTreeWidget>
#include <QVBoxLayout>

namespace ks::app {
namespace {
QIcon lampIcon(const QColor &c)
{
    QPixmap pm(14, 14);
    pm.fill(Qt::transparent);
    QPainter p(&pm);
    p.setRenderHint(QPainter::Antialiasing);
    p.setBrush(c);
    p.setPen(c.darker(160));
    p.drawEllipse(1, 1, 12, 12);
    return QIcon(pm);
}
} // namespace

RequirementsPanel::RequirementsPanel(QWidget *parent) : QWidget(parent)
{
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    m_tree = new QTreeWidget(this);
    m_tree->setColumnCount(2);
    m_tree->setHeaderLabels({tr("Requirement"), tr("Verdict")});
    m_tree->setRootIsDecorated(false);
    m_tree->header()->setSectionResizeMode(1, QHeaderView::Stretch);
    layout->addWidget(m_tree, 1);
    m_progress = new QProgressBar(this);
    m_progress->setRange(0, 1000);
    m_progress->hide();
    layout->addWidget(m_progress);
    m_grade = new QPushButton(tr("Grade"), this);
    layout->addWidget(m_grade);
    setGradeAvailable(false, tr("Build the controller (F5) to grade it."));
    connect(m_grade, &QPushButton::clicked, this, &RequirementsPanel::gradeRequested);
    connect(m_tree, &QTreeWidget::itemActivated, this, [this](QTreeWidgetItem *item, int) {
        const int i = m_tree->indexOfTopLevelItem(item);
        if (i >= 0 && i < m_lamps.size() && m_lamps[i].at_s >= 0)
            emit lampActivated(m_lamps[i].at_s);
    });
}

void RequirementsPanel::setLamps(const QList<RequirementLamp> &lamps)
{
    // Called every frame while running: rebuild the tree (and lose the selection) only on change.
    if (lamps == m_lamps && m_tree->topLevelItemCount() == lamps.size())
        return;
    m_lamps = lamps;
    m_tree->clear();
    for (const auto &l : lamps) {
        QString verdict;
        QColor colour;
        switch (l.status) {
        case RequirementLamp::Status::Pending:
            verdict = tr("not decided yet");
            colour = QColor(170, 170, 170);
            break;
        case RequirementLamp::Status::Passed:
            verdict = l.at_s >= 0 ? tr("passed at %1 s").arg(l.at_s, 0, 'f', 1) : tr("passed");
            colour = QColor(40, 170, 60);
            break;
        case RequirementLamp::Status::Failed:
            verdict = l.at_s >= 0 ? tr("failed at %1 s").arg(l.at_s, 0, 'f', 1) : tr("failed");
            colour = QColor(210, 40, 40);
            break;
        }
        if (!l.message.isEmpty())
            verdict += QStringLiteral(": ") + l.message;
        auto *item = new QTreeWidgetItem(m_tree, {QStringLiteral("%1 %2").arg(l.id, l.title), verdict});
        item->setIcon(0, lampIcon(colour));
        item->setToolTip(1, verdict);
    }
}

void RequirementsPanel::setGradeAvailable(bool available, const QString &why)
{
    m_grade->setEnabled(available);
    m_grade->setToolTip(available ? tr("Run the requirement suite and show the report") : why);
}

void RequirementsPanel::setGradeProgress(double fraction)
{
    m_progress->setVisible(fraction >= 0);
    m_progress->setValue(static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 1000));
}

} // namespace ks::app
