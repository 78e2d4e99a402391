// POSIX pseudo-terminal for the virtual Kobuki: raw 115200 8N1, non-blocking master, symlinked slave.
#include "pty_link.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

namespace ks::sim {

PtyLink::~PtyLink()
{
    if (!m_linkPath.empty())
        ::unlink(m_linkPath.c_str());
    if (m_slaveKeep >= 0)
        ::close(m_slaveKeep);
    if (m_master >= 0)
        ::close(m_master);
}

bool PtyLink::open(const std::string &linkPath, std::string *error)
{
    auto fail = [&](const std::string &what) {
        if (error)
            *error = what + ": " + std::strerror(errno);
        return false;
    };
    m_master = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (m_master < 0)
        return fail("cannot open a pseudo-terminal (posix_openpt)");
    if (::grantpt(m_master) != 0 || ::unlockpt(m_master) != 0)
        return fail("cannot unlock the pseudo-terminal");
    const char *name = ::ptsname(m_master);
    if (!name)
        return fail("cannot name the pseudo-terminal");
    m_slavePath = name;
    m_slaveKeep = ::open(name, O_RDWR | O_NOCTTY);
    if (m_slaveKeep < 0)
        return fail("cannot open " + m_slavePath);
    termios t{};
    if (::tcgetattr(m_slaveKeep, &t) == 0) {
        ::cfmakeraw(&t);   // no echo: our feedback must never come back as a "command"
        ::cfsetispeed(&t, B115200);
        ::cfsetospeed(&t, B115200);
        ::tcsetattr(m_slaveKeep, TCSANOW, &t);
    }
    ::fcntl(m_master, F_SETFL, ::fcntl(m_master, F_GETFL) | O_NONBLOCK);
    if (!linkPath.empty()) {
        struct stat st {};
        if (::lstat(linkPath.c_str(), &st) == 0) {
            if (!S_ISLNK(st.st_mode)) {
                errno = EEXIST;
                return fail("'" + linkPath + "' exists and is not a symlink (not replaced)");
            }
            ::unlink(linkPath.c_str());
        }
        if (::symlink(m_slavePath.c_str(), linkPath.c_str()) != 0)
            return fail("cannot create the symlink '" + linkPath + "'");
        m_linkPath = linkPath;
    }
    return true;
}

size_t PtyLink::write(const unsigned char *data, size_t len)
{
    ssize_t n = ::write(m_master, data, len);
    return n > 0 ? size_t(n) : 0;
}

size_t PtyLink::read(unsigned char *buf, size_t cap, int timeout_ms)
{
    pollfd p{m_master, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms < 0 ? 0 : timeout_ms) <= 0 || !(p.revents & POLLIN))
        return 0;
    ssize_t n = ::read(m_master, buf, cap);
    return n > 0 ? size_t(n) : 0;
}

} // namespace ks::sim
