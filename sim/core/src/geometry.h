// geometry.h - small 2-D polygon helpers (area, simplicity, convexity, containment) used by sim.
#pragma once

#include <algorithm>
#include <cmath>

#include "ks/sim/world.h"

namespace ks::sim::geom {

/** Signed area, m² (positive = counter-clockwise). */
inline double signedArea(const Polygon &p)
{
    double a = 0.0;
    for (size_t i = 0, n = p.size(); i < n; ++i) {
        const Vec2 &u = p[i], &v = p[(i + 1) % n];
        a += u.x * v.y - v.x * u.y;
    }
    return a / 2.0;
}

inline double cross(Vec2 o, Vec2 a, Vec2 b)
{
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

/** True if segments ab and cd intersect (touching counts). */
inline bool segmentsIntersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d)
{
    auto sgn = [](double v) { return (v > 1e-12) - (v < -1e-12); };
    int d1 = sgn(cross(c, d, a)), d2 = sgn(cross(c, d, b));
    int d3 = sgn(cross(a, b, c)), d4 = sgn(cross(a, b, d));
    if (d1 * d2 < 0 && d3 * d4 < 0)
        return true;
    auto onSeg = [](Vec2 p, Vec2 q, Vec2 r) {
        return std::min(p.x, q.x) - 1e-12 <= r.x && r.x <= std::max(p.x, q.x) + 1e-12 &&
               std::min(p.y, q.y) - 1e-12 <= r.y && r.y <= std::max(p.y, q.y) + 1e-12;
    };
    return (d1 == 0 && onSeg(c, d, a)) || (d2 == 0 && onSeg(c, d, b)) ||
           (d3 == 0 && onSeg(a, b, c)) || (d4 == 0 && onSeg(a, b, d));
}

/** Index of the first edge that crosses a non-adjacent edge, or -1 when the polygon is simple. */
inline int firstSelfIntersection(const Polygon &p)
{
    const size_t n = p.size();
    for (size_t i = 0; i < n; ++i) {
        for (size_t j = i + 1; j < n; ++j) {
            if (j == i + 1 || (i == 0 && j == n - 1))
                continue;   // adjacent edges share a vertex
            if (segmentsIntersect(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]))
                return static_cast<int>(i);
        }
    }
    return -1;
}

/** True if every turn has the same sign (assumes a simple polygon). */
inline bool isConvex(const Polygon &p)
{
    int sign = 0;
    for (size_t i = 0, n = p.size(); i < n; ++i) {
        double c = cross(p[i], p[(i + 1) % n], p[(i + 2) % n]);
        int s = (c > 1e-12) - (c < -1e-12);
        if (s == 0)
            continue;
        if (sign == 0)
            sign = s;
        else if (s != sign)
            return false;
    }
    return true;
}

/** Axis-aligned bounding box. */
struct Box {
    double minX = 0, minY = 0, maxX = 0, maxY = 0;
    bool contains(Vec2 p) const { return p.x >= minX && p.x <= maxX && p.y >= minY && p.y <= maxY; }
};

inline Box bounds(const Polygon &p)
{
    Box b{p[0].x, p[0].y, p[0].x, p[0].y};
    for (const Vec2 &v : p) {
        b.minX = std::min(b.minX, v.x);
        b.minY = std::min(b.minY, v.y);
        b.maxX = std::max(b.maxX, v.x);
        b.maxY = std::max(b.maxY, v.y);
    }
    return b;
}

/** Even-odd containment (points exactly on an edge may fall either way). */
inline bool contains(const Polygon &p, Vec2 q)
{
    bool in = false;
    for (size_t i = 0, n = p.size(), j = n - 1; i < n; j = i++) {
        const Vec2 &a = p[i], &b = p[j];
        if ((a.y > q.y) != (b.y > q.y) && q.x < (b.x - a.x) * (q.y - a.y) / (b.y - a.y) + a.x)
            in = !in;
    }
    return in;
}

/** A polygon with its bounding box, for fast repeated queries. */
struct CachedPolygon {
    Polygon points;
    Box box;
    explicit CachedPolygon(Polygon p) : points(std::move(p)), box(bounds(points)) {}
    bool contains(Vec2 q) const { return box.contains(q) && geom::contains(points, q); }
};

} // namespace ks::sim::geom
