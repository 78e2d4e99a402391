// read_file.h - the debug module's internal helper: a whole file into a string (binary, as is).
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace ks::sim::debug {

/** The whole file at `path` in *out; false when it cannot be opened. */
inline bool readWholeFile(const std::string &path, std::string *out)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return false;
    std::ostringstream ss;
    ss << in.rdbuf();
    *out = ss.str();
    return true;
}

} // namespace ks::sim::debug
