// course_api.cpp - completion entries taken from the course headers' declarations (KobukiSensorType.h).
#include "code/course_api.h"

#include <Qsci/qscilexer.h>

namespace ks::editor {

QStringList courseApiEntries()
{
    QStringList out;
    // KobukiSensors_t, in declaration order; the parameter is called `sensors` in the prototype.
    const char *const bumps[] = {"wheeldropLeft", "wheeldropRight", "bumpLeft", "bumpCenter",
                                 "bumpRight"};
    for (const char *f : bumps)
        out << QStringLiteral("sensors.bumps_wheelDrops.%1").arg(QLatin1String(f));
    const char *const flat[] = {"cliffLeft", "cliffCenter", "cliffRight", "cliffLeftSignal",
                                "cliffCenterSignal", "cliffRightSignal"};
    for (const char *f : flat)
        out << QStringLiteral("sensors.%1").arg(QLatin1String(f));
    for (const char *b : {"B0", "B1", "B2"})
        out << QStringLiteral("sensors.buttons.%1").arg(QLatin1String(b));
    const char *const rest[] = {"LeftWheelEncoder", "RightWheelEncoder", "LeftWheelCurrent",
                                "RightWheelCurrent", "LeftWheelPWM", "RightWheelPWM",
                                "LeftWheelOverCurrent", "RightWheelOverCurrent", "TimeStamp",
                                "BatteryVoltage", "chargingState", "Angle", "AngleRate"};
    for (const char *f : rest)
        out << QStringLiteral("sensors.%1").arg(QLatin1String(f));
    for (const char *a : {"x", "y", "z"})
        out << QStringLiteral("accelAxes.%1").arg(QLatin1String(a));
    // Parameters of KobukiNavigationStatechart, in prototype order.
    out << QStringLiteral("maxWheelSpeed") << QStringLiteral("netDistance")
        << QStringLiteral("netAngle") << QStringLiteral("pRightWheelSpeed")
        << QStringLiteral("pLeftWheelSpeed") << QStringLiteral("isSimulator");
    // Types and enum values of the course header.
    out << QStringLiteral("KobukiSensors_t") << QStringLiteral("KobukiBumps_WheelDrops_t")
        << QStringLiteral("KobukiButtons_t") << QStringLiteral("accelerometer_t")
        << QStringLiteral("chargerState_t") << QStringLiteral("KobukiNavigationStatechart");
    for (const char *e : {"DISCHARGING", "DOCKING_CHARGED", "DOCKING_CHARGING", "ADAPTER_CHARGED",
                          "ADAPTER_CHARGING"})
        out << QLatin1String(e);
    return out;
}

CourseApis::CourseApis(QsciLexer *lexer) : QsciAbstractAPIs(lexer)
{
    for (const QString &entry : courseApiEntries())
        m_paths << entry.split(QLatin1Char('.'));
}

void CourseApis::updateAutoCompletionList(const QStringList &context, QStringList &list)
{
    if (context.isEmpty())
        return;
    const qsizetype depth = context.size() - 1;
    const QString &partial = context.last();
    for (const QStringList &path : m_paths) {
        if (path.size() <= depth || !path[depth].startsWith(partial))
            continue;
        bool prefixMatches = true;
        for (qsizetype i = 0; i < depth && prefixMatches; ++i)
            prefixMatches = path[i] == context[i];
        if (prefixMatches && !list.contains(path[depth]))
            list << path[depth];
    }
}

QStringList CourseApis::callTips(const QStringList &, int, QsciScintilla::CallTipsStyle, QList<int> &)
{
    return {};
}

} // namespace ks::editor
