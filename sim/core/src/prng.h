// prng.h - the simulator's one noise source: xoshiro256** seeded by splitmix64, portable normals.
#pragma once

#include <cstdint>

namespace ks::sim {

/** Deterministic on every platform (no std::*_distribution, whose output varies by library). */
class Prng {
public:
    explicit Prng(uint64_t seed)
    {
        uint64_t x = seed;
        for (uint64_t &s : m_s)
            s = splitmix(x);
    }

    uint64_t next()
    {
        const uint64_t result = rotl(m_s[1] * 5, 7) * 9;
        const uint64_t t = m_s[1] << 17;
        m_s[2] ^= m_s[0];
        m_s[3] ^= m_s[1];
        m_s[1] ^= m_s[2];
        m_s[0] ^= m_s[3];
        m_s[2] ^= t;
        m_s[3] = rotl(m_s[3], 45);
        return result;
    }

    /** Uniform in [0, 1), 53 bits. */
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

    /**
     * Approximately standard normal: the Irwin-Hall sum of four 16-bit uniforms (one 64-bit draw),
     * rescaled to unit variance (bounded at +-3.46 sigma). Pure integer arithmetic and one
     * multiply, so identical on every platform and libm.
     */
    double normal()
    {
        const uint64_t r = next();
        const uint64_t s = (r & 0xFFFF) + ((r >> 16) & 0xFFFF) + ((r >> 32) & 0xFFFF) + (r >> 48);
        // (s + 2) / 65536 is the sum of four uniforms on (0, 1); its mean is 2, variance 1/3.
        return (static_cast<double>(s + 2) / 65536.0 - 2.0) * 1.7320508075688772;
    }

private:
    static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    static uint64_t splitmix(uint64_t &x)
    {
        uint64_t z = (x += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    uint64_t m_s[4];
};

} // namespace ks::sim
