// controller_fixture.h - builds controllers (the template, or given C text) into .so files for the tests.
#pragma once

#include <string>

namespace ks::test {

/** Path of the course template controller in the source tree. */
std::string templateSourcePath();

/**
 * Compiles `sourcePath` with `cc -shared -fPIC -g <flags>` against the course headers into a fresh
 * file in the test's temp dir; returns the .so path, or "" with *log set to the compiler output.
 */
std::string buildModule(const std::string &sourcePath, const std::string &flags, std::string *log);

/** Writes `text` to a new .c file in the test's temp dir and returns its path. */
std::string writeSource(const std::string &name, const std::string &text);

} // namespace ks::test
