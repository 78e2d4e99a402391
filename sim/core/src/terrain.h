// terrain.h - cached floor, hole and ramp geometry: "is there floor here?" and "how high is it?".
#pragma once

#include <cmath>
#include <vector>

#include "geometry.h"

namespace ks::sim {

/** Fast queries over a world's ground (polygons with bounding boxes, built once per world). */
class Terrain {
public:
    explicit Terrain(const WorldDef &world)
    {
        for (const Polygon &p : world.floors)
            m_floors.emplace_back(p);
        for (const HoleDef &h : world.holes)
            m_holes.emplace_back(h.outline);
        for (const RampDef &r : world.ramps) {
            Ramp ramp{geom::CachedPolygon(r.outline), {std::cos(r.direction_rad), std::sin(r.direction_rad)},
                      std::tan(r.slope_deg * 3.14159265358979323846 / 180.0), 0.0, r.baseHeight_m};
            ramp.sMin = 1e300;
            for (const Vec2 &v : r.outline)
                ramp.sMin = std::min(ramp.sMin, v.x * ramp.dir.x + v.y * ramp.dir.y);
            m_ramps.push_back(ramp);
        }
    }

    /** True where there is ground: inside a floor or ramp and not inside a hole. */
    bool onFloor(Vec2 p) const
    {
        for (const geom::CachedPolygon &h : m_holes)
            if (h.contains(p))
                return false;
        if (m_floors.empty())
            return true;   // no floors listed: the floor is infinite
        for (const geom::CachedPolygon &f : m_floors)
            if (f.contains(p))
                return true;
        for (const Ramp &r : m_ramps)
            if (r.poly.contains(p))
                return true;
        return false;
    }

    /** Ground height at p, m (0 on the base floor; the highest ramp wins); gradient in *grad. */
    double height(Vec2 p, Vec2 *grad) const
    {
        double best = 0.0;
        Vec2 g{0.0, 0.0};
        for (const Ramp &r : m_ramps) {
            if (!r.poly.contains(p))
                continue;
            double h = r.base + r.tanSlope * (p.x * r.dir.x + p.y * r.dir.y - r.sMin);
            if (h > best) {
                best = h;
                g = {r.tanSlope * r.dir.x, r.tanSlope * r.dir.y};
            }
        }
        if (grad)
            *grad = g;
        return best;
    }

    bool hasRamps() const { return !m_ramps.empty(); }

    /** True inside some ramp or plateau outline. */
    bool inRamp(Vec2 p) const
    {
        for (const Ramp &r : m_ramps)
            if (r.poly.contains(p))
                return true;
        return false;
    }

    /** Distance from p to the nearest floor, hole or ramp edge, m (infinity if there is none). */
    double hazardDistance(Vec2 p) const
    {
        double best2 = 1e300;
        auto edges = [&](const Polygon &poly) {
            for (size_t i = 0, n = poly.size(); i < n; ++i)
                best2 = std::min(best2, segmentDistance2(p, poly[i], poly[(i + 1) % n]));
        };
        for (const geom::CachedPolygon &f : m_floors)
            edges(f.points);
        for (const geom::CachedPolygon &h : m_holes)
            edges(h.points);
        for (const Ramp &r : m_ramps)
            edges(r.poly.points);
        return std::sqrt(best2);
    }

private:
    static double segmentDistance2(Vec2 p, Vec2 a, Vec2 b)
    {
        const double abx = b.x - a.x, aby = b.y - a.y;
        const double len2 = abx * abx + aby * aby;
        double t = len2 > 0 ? ((p.x - a.x) * abx + (p.y - a.y) * aby) / len2 : 0.0;
        t = std::clamp(t, 0.0, 1.0);
        const double dx = a.x + t * abx - p.x, dy = a.y + t * aby - p.y;
        return dx * dx + dy * dy;
    }

    struct Ramp {
        geom::CachedPolygon poly;
        Vec2 dir;
        double tanSlope;
        double sMin;   ///< lowest projection of the outline on dir
        double base;
    };
    std::vector<geom::CachedPolygon> m_floors;
    std::vector<geom::CachedPolygon> m_holes;
    std::vector<Ramp> m_ramps;
};

} // namespace ks::sim
