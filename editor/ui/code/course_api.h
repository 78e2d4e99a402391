// course_api.h - the course's C API as autocompletion entries (sensor fields, controller parameters).
#pragma once

#include <QStringList>

namespace ks::editor {

/**
 * Completion entries for the student's controller: every KobukiSensors_t field as a dotted path
 * ("sensors.bumps_wheelDrops.bumpLeft"), the controller's parameters, accelerometer axes and the
 * course's enum values. Order is stable (declaration order of the course header).
 */
QStringList courseApiEntries();

} // namespace ks::editor
