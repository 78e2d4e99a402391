// course_api.h - the course's C API as autocompletion entries (sensor fields, controller parameters).
#pragma once

#include <QStringList>

#include <Qsci/qsciabstractapis.h>

namespace ks::editor {

/**
 * Completion entries for the student's controller: every KobukiSensors_t field as a dotted path
 * ("sensors.bumps_wheelDrops.bumpLeft"), the controller's parameters, accelerometer axes and the
 * course's enum values. Order is stable (declaration order of the course header).
 */
QStringList courseApiEntries();

/**
 * Completion source for the C lexer built from courseApiEntries(): after "sensors." it offers
 * the struct's fields, after "sensors.bumps_wheelDrops." the bumper bits, and so on. Synchronous
 * (no preparation thread), so editors can be created and destroyed at any time.
 */
class CourseApis : public QsciAbstractAPIs {
    Q_OBJECT
public:
    explicit CourseApis(QsciLexer *lexer);
    /** `context`: the dotted words before the cursor, the last one partial ("sensors", "bu"). */
    void updateAutoCompletionList(const QStringList &context, QStringList &list) override;
    QStringList callTips(const QStringList &context, int commas, QsciScintilla::CallTipsStyle style,
                         QList<int> &shifts) override;

private:
    QList<QStringList> m_paths;   ///< each entry split at '.'
};

} // namespace ks::editor
