/* serial_posix.c - termios serial port for the Kobuki: raw 115200 8N1, non-blocking. */
#include "robot_runtime.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <termios.h>
#include <unistd.h>

int ks_serial_open(const char *path, char *err, size_t err_cap)
{
    struct termios tio;
    int fd = open(path, O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd < 0) {
        snprintf(err, err_cap, "cannot open serial device %s: %s", path, strerror(errno));
        return -1;
    }
    if (tcgetattr(fd, &tio) != 0) {
        snprintf(err, err_cap, "%s is not a serial device (tcgetattr: %s)", path, strerror(errno));
        close(fd);
        return -1;
    }
    cfmakeraw(&tio);
    tio.c_cflag &= ~(tcflag_t)(PARENB | CSTOPB | CSIZE);
#ifdef CRTSCTS
    tio.c_cflag &= ~(tcflag_t)CRTSCTS;
#endif
    tio.c_cflag |= CS8 | CLOCAL | CREAD;
    tio.c_iflag &= ~(tcflag_t)(IXON | IXOFF | IXANY);
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    if (cfsetispeed(&tio, B115200) != 0 || cfsetospeed(&tio, B115200) != 0 ||
        tcsetattr(fd, TCSANOW, &tio) != 0) {
        snprintf(err, err_cap, "cannot set %s to 115200 8N1 raw: %s", path, strerror(errno));
        close(fd);
        return -1;
    }
    tcflush(fd, TCIFLUSH);
    return fd;
}

int ks_serial_write_all(int fd, const unsigned char *data, size_t len, int timeout_ms)
{
    size_t off = 0;
    while (off < len) {
        ssize_t n = write(fd, data + off, len - off);
        if (n > 0) {
            off += (size_t)n;
            continue;
        }
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
            struct pollfd p;
            int r;
            p.fd = fd;
            p.events = POLLOUT;
            p.revents = 0;
            r = poll(&p, 1, timeout_ms);
            if (r > 0)
                continue;
            if (r == 0)
                errno = ETIMEDOUT;
            else if (errno == EINTR)
                continue;
            return -1;
        }
        if (n == 0)
            errno = EIO;
        return -1;
    }
    return 0;
}

void ks_serial_drain(int fd)
{
    (void)tcdrain(fd);
}
