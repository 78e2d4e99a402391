// pty_link.h - the virtual Kobuki's serial port: a pseudo-terminal (seam for other platforms).
#pragma once

#include <cstddef>
#include <string>

namespace ks::sim {

/** A pty master the virtual Kobuki talks through; the robot program opens the slave side. */
class PtyLink {
public:
    PtyLink() = default;
    ~PtyLink();
    PtyLink(const PtyLink &) = delete;
    PtyLink &operator=(const PtyLink &) = delete;

    /** Opens a raw pty and, if linkPath is not empty, a symlink to its slave. */
    bool open(const std::string &linkPath, std::string *error);
    const std::string &slavePath() const { return m_slavePath; }

    /** Writes what fits without blocking; returns bytes written (0 when the buffer is full). */
    size_t write(const unsigned char *data, size_t len);
    /** Waits up to timeout_ms for input, then reads what is there; returns bytes (0 = none). */
    size_t read(unsigned char *buf, size_t cap, int timeout_ms);

private:
    int m_master = -1;
    int m_slaveKeep = -1;   // held open so the master never sees EIO before the robot opens it
    std::string m_slavePath;
    std::string m_linkPath;
};

} // namespace ks::sim
