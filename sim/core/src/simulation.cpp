// simulation.cpp - the Kobuki model: differential drive in Box2D, 50 Hz sensor packets, the nav loop.
//
// Sections: setup (Box2D bodies from the world) | physics step (wheels, traction, contacts, stall,
// falls) | sensor packet (bumpers, cliffs, drops, encoders, gyro, buttons, motors) |
// accelerometer | tick (controller call + physics to the next call) | accessors.
#include "ks/sim/simulation.h"
#include "ks/sim/events.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ks/kobuki.h"
#include "ks/sim/debug_draw.h"
#include "prng.h"
#include "terrain.h"

namespace ks::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGravity_m_s2 = 9.81;
constexpr int64_t kPacketPeriod_us = 20000;      // the Kobuki streams feedback at 50 Hz
constexpr double kObstacleFloorMu = 0.3;         // movable obstacles sliding on the floor
constexpr double kCasterOffset_m = 0.12;         // front/back casters ahead of/behind the axle (support)
constexpr double kBatteryDrain_V_per_h = 0.5;

/** Wraps to [-half, half) where period = 2 * half; the common in-range case costs two compares. */
double wrapPeriod(double a, double half)
{
    if (a >= -half && a < half)
        return a;
    a = std::fmod(a + half, 2.0 * half);
    if (a < 0)
        a += 2.0 * half;
    return a - half;
}

double wrapPi(double a) { return wrapPeriod(a, kPi); }

double wrap180(double d) { return wrapPeriod(d, 180.0); }

template <typename T>
T clampRound(double v)
{
    const double lo = static_cast<double>(std::numeric_limits<T>::min());
    const double hi = static_cast<double>(std::numeric_limits<T>::max());
    v = std::clamp(v, lo, hi);
    // Half away from zero; truncating casts instead of floor() (a libm call without SSE4.1).
    const int64_t r = v >= 0.0 ? static_cast<int64_t>(v + 0.5) : -static_cast<int64_t>(0.5 - v);
    return static_cast<T>(std::clamp<int64_t>(r, static_cast<int64_t>(lo), static_cast<int64_t>(hi)));
}

void noController(const int16_t, const int32_t, const int32_t, const KobukiSensors_t,
                  const accelerometer_t, int16_t *const, int16_t *const, const bool)
{
}

} // namespace

double controlPeriod(KsProfile profile)
{
    return profile == KS_PROFILE_CYBERSIM ? KS_CYBERSIM_PERIOD_MS / 1000.0 : KS_ROBOT_PERIOD_MS / 1000.0;
}

void applyInjections(const std::vector<SensorInjection> &injections, double t_s, KobukiSensors_t &s,
                     accelerometer_t &accel)
{
    const uint16_t drop = RobotParams{}.cliffDropSignal;
    auto cliff = [drop](bool &flag, uint16_t &signal) {
        flag = true;
        signal = drop;
    };
    for (const SensorInjection &in : injections) {
        if (!(t_s >= in.from_s - 1e-9 && t_s < in.to_s - 1e-9))
            continue;
        switch (in.kind) {
        case InjectKind::BumpLeft: s.bumps_wheelDrops.bumpLeft = true; break;
        case InjectKind::BumpCenter: s.bumps_wheelDrops.bumpCenter = true; break;
        case InjectKind::BumpRight: s.bumps_wheelDrops.bumpRight = true; break;
        case InjectKind::CliffLeft: cliff(s.cliffLeft, s.cliffLeftSignal); break;
        case InjectKind::CliffCenter: cliff(s.cliffCenter, s.cliffCenterSignal); break;
        case InjectKind::CliffRight: cliff(s.cliffRight, s.cliffRightSignal); break;
        case InjectKind::WheelDropLeft: s.bumps_wheelDrops.wheeldropLeft = true; break;
        case InjectKind::WheelDropRight: s.bumps_wheelDrops.wheeldropRight = true; break;
        case InjectKind::PickUp:
            s.bumps_wheelDrops.wheeldropLeft = s.bumps_wheelDrops.wheeldropRight = true;
            cliff(s.cliffLeft, s.cliffLeftSignal);
            cliff(s.cliffCenter, s.cliffCenterSignal);
            cliff(s.cliffRight, s.cliffRightSignal);
            break;
        case InjectKind::Accel: accel = in.accel; break;
        }
    }
}

struct Simulation::Impl {
    // Impl holds a b2World (~100 KB with its stack allocator). Freeing it at the top of the heap
    // makes glibc trim and the next Simulation fault the pages back in (~2 ms per construction
    // measured); one spare block per thread keeps back-to-back runs (suites, tests) fast.
    static void *operator new(size_t size);
    static void operator delete(void *p, size_t size);

    WorldDef world;
    SimConfig config;
    RobotParams P;
    Terrain terrain;
    Prng rng;
    KsLoop loop{};

    b2World b2{b2Vec2(0.0f, 0.0f)};
    b2Body *ground = nullptr;
    b2Body *robot = nullptr;
    std::vector<b2Body *> obstacleBodies;

    int64_t t_us = 0;
    int64_t period_us = 80000;
    int64_t step_us = 10000;
    int64_t nextPacket_us = kPacketPeriod_us;
    uint32_t ticks = 0;

    // wheels (m/s and m of travel), noise constants drawn once from the seed
    double wheelL = 0.0, wheelR = 0.0;
    double targetL = 0.0, targetR = 0.0;
    double prevForward = 0.0, forwardAccel = 0.0;
    double travelL = 0.0, travelR = 0.0;
    double encScaleL = 1.0, encScaleR = 1.0;
    uint16_t encStartL = 0, encStartR = 0;
    double gyroDrift_deg_s = 0.0;
    double yawStart = 0.0;
    double stallL_s = 0.0, stallR_s = 0.0;
    double loadL = 0.0, loadR = 0.0;           // 0..1, share of stall current
    double slopeLoad = 0.0;                    // 0..1, from gravity along the heading
    double zPrev = 0.0;
    bool fell = false;
    bool dropL = false, dropR = false;

    // The true state (double precision). Box2D runs only near obstacles or while a movable one moves;
    // in open space the same traction model is integrated here and Box2D's copy goes stale.
    double px = 0.0, py = 0.0, yawNow = 0.0;     // yaw unwrapped
    double cosYaw = 1.0, sinYaw = 0.0;
    double vx = 0.0, vy = 0.0, w = 0.0;
    bool b2Synced = true;
    Simulation::Stats stats;
    std::vector<geom::Box> obstacleBoxes;        // fixture AABBs (movable ones refreshed after steps)
    std::vector<size_t> movableIndices;

    // Ground safe zone: while the centre stays within safeRadius of safeCentre, every sensor and
    // wheel point is on flat floor, so no terrain query is needed.
    bool safeValid = false;
    Vec2 safeCentre;
    double safeRadius = 0.0;
    Vec2 lastSafeTry{1e300, 1e300};
    double reach = 0.0;

    // bumper contacts accumulated since the last packet
    bool contactL = false, contactC = false, contactR = false;
    int contactObstacle = -1;

    bool manual[3] = {false, false, false};
    std::vector<PressDef> presses;

    KobukiSensors_t packet{};
    int packetContact = -1;
    TraceRow last{};

    int32_t (*probe)(void *) = nullptr;
    void *probeCtx = nullptr;

    Impl(const WorldDef &def, const SimConfig &c)
        : world(def), config(c), P(def.robot), terrain(def), rng(c.seed ^ 0x4B6F62756B69ull)
    {
    }

    // ---- setup ----

    void setup(KsControllerFn controller)
    {
        period_us = std::llround(controlPeriod(config.profile) * 1e6);
        step_us = std::clamp<int64_t>(std::llround(config.physicsStep_s * 1e6), 100, period_us);

        KsLoopConfig lc;
        ks_loop_config_default(&lc, config.profile, true);
        // No controller: one that never writes its outputs (a fatal fault at the first tick).
        ks_loop_init(&loop, &lc, controller ? controller : noController);

        // Noise constants: same order of draws for every config, so a seed means the same robot.
        const double sL = rng.normal(), sR = rng.normal();
        encStartL = static_cast<uint16_t>(rng.next() >> 48);
        encStartR = static_cast<uint16_t>(rng.next() >> 48);
        const bool driftPositive = (rng.next() >> 63) != 0;
        if (config.noise) {
            encScaleL = 1.0 + P.encoderSlip * sL;
            encScaleR = 1.0 + P.encoderSlip * sR;
            gyroDrift_deg_s = driftPositive ? P.gyroDrift_deg_s : -P.gyroDrift_deg_s;
        }

        if (!config.presses.empty())
            presses = config.presses;
        else if (config.useWorldPresses && !world.presses.empty())
            presses = world.presses;
        else if (config.profile == KS_PROFILE_CYBERSIM && config.defaultPress)
            presses = {PressDef{0, 1.0, 0.25}};

        // No continuous collision: at <= 0.7 m/s a step moves <= 7 mm (at 10 ms), far less than any
        // wall is thick, and the time-of-impact pass was ~40 % of Box2D's cost.
        b2.SetContinuousPhysics(false);
        b2BodyDef gd;
        ground = b2.CreateBody(&gd);
        for (size_t i = 0; i < world.obstacles.size(); ++i) {
            obstacleBodies.push_back(createObstacle(world.obstacles[i], i));
            obstacleBoxes.push_back(fixtureBox(obstacleBodies.back()));
            if (world.obstacles[i].movable)
                movableIndices.push_back(i);
        }
        createStepWalls();
        px = world.start.x_m;
        py = world.start.y_m;
        setYaw(world.start.yaw_rad);
        for (double d : {P.bodyRadius_m, std::hypot(P.cliffLeftX_m, P.cliffLeftY_m),
                         std::hypot(P.cliffCenterX_m, P.cliffCenterY_m),
                         std::hypot(P.cliffRightX_m, P.cliffRightY_m), P.wheelBase_m / 2})
            reach = std::max(reach, d);
        reach += 0.02;

        b2BodyDef rd;
        rd.type = b2_dynamicBody;
        rd.position.Set(static_cast<float>(world.start.x_m), static_cast<float>(world.start.y_m));
        rd.angle = static_cast<float>(world.start.yaw_rad);
        rd.allowSleep = false;
        robot = b2.CreateBody(&rd);
        b2CircleShape circle;
        circle.m_radius = static_cast<float>(P.bodyRadius_m);
        b2FixtureDef fd;
        fd.shape = &circle;
        fd.density = static_cast<float>(P.mass_kg / (kPi * P.bodyRadius_m * P.bodyRadius_m));
        fd.friction = 0.1f;   // bumper plastic on a wall: low friction
        fd.restitution = 0.0f;
        robot->CreateFixture(&fd);
        // The wheels resist being turned by a contact: a large yaw inertia keeps glancing contacts
        // from spinning the body (the commanded yaw rate is set directly each step).
        b2MassData md;
        robot->GetMassData(&md);
        md.I *= 20.0f;
        robot->SetMassData(&md);
        yawStart = world.start.yaw_rad;
        zPrev = terrain.height({world.start.x_m, world.start.y_m}, nullptr);

        samplePacket();
        last = TraceRow{};
        last.t_s = 0.0;
        fillPose(last);
        last.sensors = packet;
        last.contactObstacle = packetContact;
        last.events = eventsOf(packet, KobukiSensors_t{});
    }

    /** Tight bounding box of an obstacle (the broad-phase one is fattened by 0.1 m). */
    static geom::Box fixtureBox(const b2Body *body)
    {
        b2AABB a;
        body->GetFixtureList()->GetShape()->ComputeAABB(&a, body->GetTransform(), 0);
        return {a.lowerBound.x, a.lowerBound.y, a.upperBound.x, a.upperBound.y};
    }

    /**
     * The raised sides of ramps and plateaus are walls seen from the lower floor (the robot cannot
     * climb more than ~12 mm), but drop-offs seen from above: one-sided Box2D edges facing out.
     * Sampled every 5 cm along each outline edge; consecutive wall samples become one edge.
     */
    void createStepWalls()
    {
        constexpr double kStep_m = 0.02, kSample_m = 0.05, kProbe_m = 0.01;
        b2Body *walls = nullptr;
        for (const RampDef &r : world.ramps) {
            const Polygon &poly = r.outline;   // counter-clockwise: the outside is on the right
            for (size_t i = 0, n = poly.size(); i < n; ++i) {
                const Vec2 a = poly[i], b = poly[(i + 1) % n];
                const double len = std::hypot(b.x - a.x, b.y - a.y);
                if (len < 1e-6)
                    continue;
                const Vec2 d{(b.x - a.x) / len, (b.y - a.y) / len}, out{d.y, -d.x};
                const int samples = std::max(1, static_cast<int>(std::ceil(len / kSample_m)));
                auto isWall = [&](int k) {
                    const double t = (k + 0.5) * len / samples;
                    const Vec2 p{a.x + d.x * t, a.y + d.y * t};
                    const Vec2 in{p.x - out.x * kProbe_m, p.y - out.y * kProbe_m};
                    const Vec2 o{p.x + out.x * kProbe_m, p.y + out.y * kProbe_m};
                    return terrain.onFloor(o) &&
                           terrain.height(in, nullptr) - terrain.height(o, nullptr) > kStep_m;
                };
                for (int k = 0; k < samples;) {
                    if (!isWall(k)) {
                        ++k;
                        continue;
                    }
                    int end = k;
                    while (end + 1 < samples && isWall(end + 1))
                        ++end;
                    const double t0 = static_cast<double>(k) * len / samples;
                    const double t1 = static_cast<double>(end + 1) * len / samples;
                    const b2Vec2 v1(static_cast<float>(a.x + d.x * t0), static_cast<float>(a.y + d.y * t0));
                    const b2Vec2 v2(static_cast<float>(a.x + d.x * t1), static_cast<float>(a.y + d.y * t1));
                    const b2Vec2 dir(static_cast<float>(d.x), static_cast<float>(d.y));
                    if (!walls) {
                        b2BodyDef bd;
                        walls = b2.CreateBody(&bd);
                    }
                    b2EdgeShape edge;
                    edge.SetOneSided(v1 - dir, v1, v2, v2 + dir);
                    b2FixtureDef fd;
                    fd.shape = &edge;
                    fd.friction = 0.3f;
                    fd.userData.pointer = 0;   // not a world obstacle: contactObstacle stays -1
                    b2Fixture *f = walls->CreateFixture(&fd);
                    b2AABB box;
                    f->GetShape()->ComputeAABB(&box, walls->GetTransform(), 0);
                    obstacleBoxes.push_back({box.lowerBound.x, box.lowerBound.y, box.upperBound.x,
                                             box.upperBound.y});
                    k = end + 1;
                }
            }
        }
    }

    b2Body *createObstacle(const ObstacleDef &o, size_t index)
    {
        b2BodyDef bd;
        bd.type = o.movable ? b2_dynamicBody : b2_staticBody;
        bd.awake = false;   // a movable obstacle at rest sleeps until something touches it
        bd.position.Set(static_cast<float>(o.center.x), static_cast<float>(o.center.y));
        bd.angle = static_cast<float>(o.yaw_rad);
        b2Body *body = b2.CreateBody(&bd);
        b2FixtureDef fd;
        fd.friction = 0.3f;
        fd.userData.pointer = index + 1;
        b2PolygonShape poly;
        b2CircleShape circle;
        double area = 0.0;
        // Worlds built in code skip the loader's checks: keep every shape at least 1 mm across.
        constexpr double kMin_m = 0.001;
        if (o.kind == ShapeKind::Box) {
            const double sx = std::max(o.size.x, kMin_m), sy = std::max(o.size.y, kMin_m);
            poly.SetAsBox(static_cast<float>(sx / 2), static_cast<float>(sy / 2));
            fd.shape = &poly;
            area = sx * sy;
        } else if (o.kind == ShapeKind::Circle) {
            const double r = std::max(o.radius_m, kMin_m);
            circle.m_radius = static_cast<float>(r);
            fd.shape = &circle;
            area = kPi * r * r;
        } else {
            b2Vec2 pts[b2_maxPolygonVertices];
            const int n = static_cast<int>(std::min<size_t>(o.points.size(), b2_maxPolygonVertices));
            for (int i = 0; i < n; ++i)
                pts[i].Set(static_cast<float>(o.points[static_cast<size_t>(i)].x),
                           static_cast<float>(o.points[static_cast<size_t>(i)].y));
            area = std::fabs(geom::signedArea(o.points));
            if (n >= 3 && area > kMin_m * kMin_m)
                poly.Set(pts, n);   // the loader checked: convex, at most 8 points, non-zero area
            else
                poly.SetAsBox(static_cast<float>(kMin_m), static_cast<float>(kMin_m));
            area = std::max(area, kMin_m * kMin_m);
            fd.shape = &poly;
        }
        fd.density = o.movable ? static_cast<float>(o.mass_kg / std::max(area, 1e-6)) : 0.0f;
        body->CreateFixture(&fd);
        if (o.movable) {
            // Coulomb friction with the floor (a top-down world has no gravity to press it down).
            b2FrictionJointDef jd;
            jd.Initialize(ground, body, body->GetWorldCenter());
            const double normal = o.mass_kg * kGravity_m_s2;
            jd.maxForce = static_cast<float>(kObstacleFloorMu * normal);
            jd.maxTorque = static_cast<float>(kObstacleFloorMu * normal * std::sqrt(area) / 3.0);
            b2.CreateJoint(&jd);
        }
        return body;
    }

    // ---- geometry of the robot ----

    Vec2 centre() const { return {px, py}; }

    double yaw() const { return yawNow; }

    void setYaw(double a)
    {
        yawNow = a;
        cosYaw = std::cos(a);
        sinYaw = std::sin(a);
    }

    Vec2 bodyPoint(double bx, double by) const
    {
        return {px + cosYaw * bx - sinYaw * by, py + sinYaw * bx + cosYaw * by};
    }

    /** True while every robot point is certainly over flat floor (see safeCentre). */
    bool inSafeZone()
    {
        if (safeValid) {
            const double dx = px - safeCentre.x, dy = py - safeCentre.y;
            if (dx * dx + dy * dy < safeRadius * safeRadius)
                return true;
            safeValid = false;
        }
        // Retry only after moving a little: near an edge the distance scan would run every step.
        const double tx = px - lastSafeTry.x, ty = py - lastSafeTry.y;
        if (tx * tx + ty * ty < 0.05 * 0.05)
            return false;
        lastSafeTry = {px, py};
        const Vec2 c{px, py};
        if (!terrain.onFloor(c) || terrain.inRamp(c))
            return false;
        const double margin = terrain.hazardDistance(c) - reach;
        if (margin <= 0.02)
            return false;
        safeValid = true;
        safeCentre = c;
        safeRadius = margin;
        return true;
    }

    /** True when the ground under p is missing or lies well below the robot's own plane. */
    bool groundMissing(Vec2 p, double threshold_m) const
    {
        if (!terrain.onFloor(p))
            return true;
        if (!terrain.hasRamps())
            return false;
        Vec2 g;
        const Vec2 o = centre();
        const double zc = terrain.height(o, &g);
        const double plane = zc + g.x * (p.x - o.x) + g.y * (p.y - o.y);
        return plane - terrain.height(p, nullptr) > threshold_m;
    }

    // ---- physics step ----

    /** True when Box2D must run this step: an obstacle is within reach or a movable one moves. */
    bool needsBox2D(double h) const
    {
        for (size_t i : movableIndices)
            if (obstacleBodies[i]->IsAwake())
                return true;
        // Box2D's polygon skin (1 cm) plus this step's travel plus a margin, so that Box2D has the
        // contact pair before the shapes touch.
        const double m = P.bodyRadius_m + 0.03 + 2.0 * (std::fabs(vx) + std::fabs(vy)) * h;
        for (const geom::Box &b : obstacleBoxes)
            if (px + m >= b.minX && px - m <= b.maxX && py + m >= b.minY && py - m <= b.maxY)
                return true;
        return false;
    }

    void physicsStep(double h)
    {
        const double dv = P.wheelAccel_m_s2 * h;
        wheelL += std::clamp(targetL - wheelL, -dv, dv);
        wheelR += std::clamp(targetR - wheelR, -dv, dv);
        travelL += wheelL * h;   // encoders follow the wheels, not the body (slip when pushing)
        travelR += wheelR * h;
        const double forward = (wheelL + wheelR) / 2;
        forwardAccel = (forward - prevForward) / h;
        prevForward = forward;

        if (fell) {
            loadL = loadR = 0.0;
            return;
        }

        const double vl = wheelL * (dropL ? P.droppedWheelTraction : 1.0);
        const double vr = wheelR * (dropR ? P.droppedWheelTraction : 1.0);
        const double v = (vl + vr) / 2.0;
        const double wantW = (vr - vl) / P.wheelBase_m;
        // Velocity along the chord of the arc driven in this step: free motion is exact. One sincos
        // of the half step angle gives the chord direction and the heading's rotation.
        const double half = wantW * h / 2.0;
        double sh = 0.0, ch = 1.0;
        if (half != 0.0) {
            sh = std::sin(half);
            ch = std::cos(half);
        }
        const double chord = std::fabs(half) > 1e-9 ? v * sh / half : v;
        const double dirCos = cosYaw * ch - sinYaw * sh, dirSin = sinYaw * ch + cosYaw * sh;
        const double wantX = chord * dirCos, wantY = chord * dirSin;

        const bool safe = inSafeZone();
        double cx = vx, cy = vy;
        double normalShare = 1.0;
        slopeLoad = 0.0;
        if (!safe && terrain.hasRamps()) {
            Vec2 g;
            terrain.height(centre(), &g);
            const double k = 1.0 / std::sqrt(1.0 + g.x * g.x + g.y * g.y);   // cos(slope)
            cx -= kGravity_m_s2 * g.x * k * h;                               // g sin(slope) downhill
            cy -= kGravity_m_s2 * g.y * k * h;
            normalShare = k;
            // Share of the traction the motors spend holding against the slope along the heading.
            slopeLoad = std::min(1.0, std::fabs((g.x * cosYaw + g.y * sinYaw) * k) / P.tractionMu);
        }
        // Wheels can change the body's velocity only as fast as traction allows.
        double ex = wantX - cx, ey = wantY - cy;
        const double e = std::sqrt(ex * ex + ey * ey);
        const double maxDv = P.tractionMu * kGravity_m_s2 * normalShare * h;
        if (e > maxDv) {
            ex *= maxDv / e;
            ey *= maxDv / e;
        }
        vx = cx + ex;
        vy = cy + ey;
        w = wantW;

        ++stats.physicsSteps;
        if (needsBox2D(h)) {
            ++stats.box2dSteps;
            if (!b2Synced)
                robot->SetTransform(b2Vec2(static_cast<float>(px), static_cast<float>(py)),
                                    static_cast<float>(yawNow));
            robot->SetLinearVelocity(b2Vec2(static_cast<float>(vx), static_cast<float>(vy)));
            robot->SetAngularVelocity(static_cast<float>(w));
            b2.Step(static_cast<float>(h), 6, 2);
            b2Synced = true;
            const b2Vec2 p = robot->GetPosition();
            const b2Vec2 lv = robot->GetLinearVelocity();
            px = p.x;
            py = p.y;
            setYaw(robot->GetAngle());
            vx = lv.x;
            vy = lv.y;
            w = robot->GetAngularVelocity();
            for (size_t i : movableIndices)
                obstacleBoxes[i] = fixtureBox(obstacleBodies[i]);
            collectContacts();
        } else {
            // Same integration as Box2D's (velocity, then position), in double precision.
            px += vx * h;
            py += vy * h;
            if (w == wantW) {
                // Rotate the cached heading by 2 * half (no trig); renormalise against drift.
                yawNow += w * h;
                const double c = cosYaw * (ch * ch - sh * sh) - sinYaw * (2.0 * sh * ch);
                const double sn = sinYaw * (ch * ch - sh * sh) + cosYaw * (2.0 * sh * ch);
                const double k = (3.0 - (c * c + sn * sn)) / 2.0;   // first-order 1/|(c, s)|
                cosYaw = c * k;
                sinYaw = sn * k;
            } else {
                setYaw(yawNow + w * h);
            }
            b2Synced = false;
        }
        updateStall(h);

        if (safe && inSafeZone()) {
            dropL = dropR = false;
            zPrev = 0.0;
            return;
        }
        const Vec2 o = centre();
        const double z = terrain.height(o, nullptr);
        if (!bodySupported() || zPrev - z > P.fallHeight_m) {
            fell = true;
            vx = vy = w = 0.0;
            robot->SetTransform(b2Vec2(static_cast<float>(px), static_cast<float>(py)),
                                static_cast<float>(yawNow));
            robot->SetLinearVelocity(b2Vec2(0, 0));
            robot->SetAngularVelocity(0);
            robot->SetType(b2_staticBody);
            b2Synced = true;
        }
        zPrev = z;
        dropL = groundMissing(bodyPoint(0.0, P.wheelBase_m / 2), P.cliffDropThreshold_m);
        dropR = groundMissing(bodyPoint(0.0, -P.wheelBase_m / 2), P.cliffDropThreshold_m);
    }

    /**
     * The body rests on four ground contacts around its centre: the wheels (body y = +-wheelBase/2)
     * and the front and back casters (body x = +-kCasterOffset_m). It keeps its support while two
     * opposite contacts have ground under them (the centre lies on the line between them): a wheel
     * over a groove narrower than the wheelbase is a wheel drop, not a fall; the robot falls when
     * only one contact, or two neighbouring ones, are left (its centre is over the void).
     */
    bool bodySupported() const
    {
        const bool left = terrain.onFloor(bodyPoint(0.0, P.wheelBase_m / 2));
        const bool right = terrain.onFloor(bodyPoint(0.0, -P.wheelBase_m / 2));
        const bool front = terrain.onFloor(bodyPoint(kCasterOffset_m, 0.0));
        const bool back = terrain.onFloor(bodyPoint(-kCasterOffset_m, 0.0));
        return (left && right) || (front && back);
    }

    void collectContacts()
    {
        const double heading = yaw();
        const Vec2 c = centre();
        for (b2ContactEdge *ce = robot->GetContactList(); ce; ce = ce->next) {
            b2Contact *contact = ce->contact;
            if (!contact->IsTouching())
                continue;
            b2Fixture *other = contact->GetFixtureA()->GetBody() == robot ? contact->GetFixtureB()
                                                                         : contact->GetFixtureA();
            const int index = static_cast<int>(other->GetUserData().pointer) - 1;
            b2WorldManifold wm;
            contact->GetWorldManifold(&wm);
            const int n = contact->GetManifold()->pointCount;
            for (int i = 0; i < n; ++i) {
                const double rel = wrapPi(std::atan2(wm.points[i].y - c.y, wm.points[i].x - c.x) - heading);
                const double deg = rel * 180.0 / kPi;
                if (deg > 90.0 || deg < -90.0)
                    continue;   // the bumper covers the front half only
                if (deg >= 30.0)
                    contactL = true;
                else if (deg <= -30.0)
                    contactR = true;
                else
                    contactC = true;
                if (contactObstacle < 0)
                    contactObstacle = index;
            }
        }
    }

    void updateStall(double h)
    {
        const double fwd = vx * cosYaw + vy * sinYaw;
        const double actL = fwd - w * P.wheelBase_m / 2, actR = fwd + w * P.wheelBase_m / 2;
        auto update = [&](double wheel, double actual, bool dropped, double &stall_s, double &load) {
            double slip = 0.0;
            if (std::fabs(wheel) > 0.01 && !dropped)
                slip = std::clamp((std::fabs(wheel) - std::copysign(1.0, wheel) * actual) /
                                      std::fabs(wheel),
                                  0.0, 1.0);
            load = std::max(slip, slopeLoad);
            if (slip > 0.5)
                stall_s += h;
            else
                stall_s = 0.0;
        };
        update(wheelL, actL, dropL, stallL_s, loadL);
        update(wheelR, actR, dropR, stallR_s, loadR);
    }

    // ---- sensor packet ----

    bool buttonDown(int b, double t) const
    {
        if (manual[b])
            return true;
        for (const PressDef &p : presses)
            if (p.button == b && t >= p.at_s && t < p.at_s + p.hold_s)
                return true;
        return false;
    }

    double noise(double sigma) { return config.noise && sigma > 0.0 ? sigma * rng.normal() : 0.0; }

    uint16_t cliffSignal(bool cliff)
    {
        const double base = cliff ? P.cliffDropSignal : P.cliffFloorSignal;
        const double sigma = cliff ? P.cliffSignalNoise * 0.25 : P.cliffSignalNoise;
        return clampRound<uint16_t>(std::min(base + noise(sigma), 4095.0));
    }

    void samplePacket()
    {
        const double t = static_cast<double>(t_us) / 1e6;
        KobukiSensors_t s{};
        s.bumps_wheelDrops.bumpLeft = contactL;
        s.bumps_wheelDrops.bumpCenter = contactC;
        s.bumps_wheelDrops.bumpRight = contactR;
        packetContact = contactObstacle;
        contactL = contactC = contactR = false;
        contactObstacle = -1;

        s.bumps_wheelDrops.wheeldropLeft = fell || dropL;
        s.bumps_wheelDrops.wheeldropRight = fell || dropR;
        if (fell) {
            s.cliffLeft = s.cliffCenter = s.cliffRight = true;
        } else if (!inSafeZone()) {
            const double th = P.cliffDropThreshold_m;
            s.cliffLeft = groundMissing(bodyPoint(P.cliffLeftX_m, P.cliffLeftY_m), th);
            s.cliffCenter = groundMissing(bodyPoint(P.cliffCenterX_m, P.cliffCenterY_m), th);
            s.cliffRight = groundMissing(bodyPoint(P.cliffRightX_m, P.cliffRightY_m), th);
        }
        s.cliffLeftSignal = cliffSignal(s.cliffLeft);
        s.cliffCenterSignal = cliffSignal(s.cliffCenter);
        s.cliffRightSignal = cliffSignal(s.cliffRight);

        s.buttons.B0 = buttonDown(0, t);
        s.buttons.B1 = buttonDown(1, t);
        s.buttons.B2 = buttonDown(2, t);

        const double tpm = P.ticksPerMeter;
        s.LeftWheelEncoder = static_cast<uint16_t>(
            (static_cast<int64_t>(encStartL) + static_cast<int64_t>(std::floor(travelL * tpm * encScaleL))) & 0xFFFF);
        s.RightWheelEncoder = static_cast<uint16_t>(
            (static_cast<int64_t>(encStartR) + static_cast<int64_t>(std::floor(travelR * tpm * encScaleR))) & 0xFFFF);

        auto current = [&](double wheel, double load) {
            const double cruise = P.freeCurrent_A * std::min(1.0, std::fabs(wheel) / 0.2);
            return cruise + (P.stallCurrent_A - cruise) * load;
        };
        s.LeftWheelCurrent = clampRound<int16_t>(current(wheelL, loadL) * 100.0);   // 10 mA units
        s.RightWheelCurrent = clampRound<int16_t>(current(wheelR, loadR) * 100.0);
        auto pwm = [&](double wheel, double load) {
            const double duty = wheel / P.maxWheelSpeed_m_s * (1.0 + load);
            return clampRound<int8_t>(std::clamp(duty, -1.0, 1.0) * 100.0);
        };
        s.LeftWheelPWM = pwm(wheelL, loadL);
        s.RightWheelPWM = pwm(wheelR, loadR);
        s.LeftWheelOverCurrent = stallL_s > P.overCurrentAfter_s;
        s.RightWheelOverCurrent = stallR_s > P.overCurrentAfter_s;

        s.TimeStamp = static_cast<uint16_t>((t_us / 1000) & 0xFFFF);
        const double volts = P.batteryVoltage_V - kBatteryDrain_V_per_h * t / 3600.0;
        s.BatteryVoltage = clampRound<uint8_t>(volts * 10.0);
        s.chargingState = DISCHARGING;

        const double rel_deg = (yaw() - yawStart) * 180.0 / kPi + gyroDrift_deg_s * t +
                               noise(P.gyroNoise_deg);
        s.Angle = clampRound<int16_t>(wrap180(rel_deg) * 100.0);
        const double rate_deg_s = w * 180.0 / kPi +
                                  gyroDrift_deg_s + noise(P.gyroNoise_deg);
        s.AngleRate = clampRound<int16_t>(rate_deg_s * 100.0);
        packet = s;
        ++stats.packets;
    }

    // ---- accelerometer ----

    accelerometer_t accelerometer()
    {
        const double fx = cosYaw, fy = sinYaw;
        Vec2 g{0.0, 0.0};
        if (!inSafeZone())
            terrain.height(centre(), &g);
        // Surface frame: normal n, forward f (heading on the surface), left l = n x f.
        const double nl = std::sqrt(1.0 + g.x * g.x + g.y * g.y);
        const double nx = -g.x / nl, ny = -g.y / nl, nz = 1.0 / nl;
        const double fz0 = g.x * fx + g.y * fy;
        const double flen = std::sqrt(1.0 + fz0 * fz0);
        const double f3x = fx / flen, f3y = fy / flen, f3z = fz0 / flen;
        const double lz = nx * f3y - ny * f3x;
        // Specific force in g: the up direction seen in the body frame plus the body's acceleration.
        const double v = fell ? 0.0 : (wheelL + wheelR) / 2;
        double bodyX = f3z + (fell ? 0.0 : forwardAccel) / kGravity_m_s2;
        double bodyY = lz + v * w / kGravity_m_s2;
        double bodyZ = nz;

        accelerometer_t out;
        if (config.profile == KS_PROFILE_CYBERSIM) {
            out.x = -bodyY;   // CyberSim: forward on +Y, x to the right
            out.y = bodyX;
        } else {
            out.x = bodyX;    // myRIO on the robot: +X drive direction, +Y to the right
            out.y = -bodyY;
        }
        out.z = bodyZ;
        if (P.mountTiltX_deg != 0.0) {
            const double t = P.mountTiltX_deg * kPi / 180.0, c = std::cos(t), s = std::sin(t);
            const double y = out.y, z = out.z;
            out.y = c * y + s * z;
            out.z = -s * y + c * z;
        }
        out.x += noise(P.accelNoise_g);
        out.y += noise(P.accelNoise_g);
        out.z += noise(P.accelNoise_g);
        return out;
    }

    // ---- tick ----

    void fillPose(TraceRow &row) const
    {
        const Vec2 o = centre();
        row.pose = {o.x, o.y, wrapPi(yaw())};
        Vec2 g;
        row.z_m = terrain.height(o, &g);
        const double fx = cosYaw, fy = sinYaw;
        row.pitch_rad = std::atan(g.x * fx + g.y * fy);
        row.roll_rad = std::atan(-g.x * fy + g.y * fx);
        row.forwardSpeed_m_s = vx * fx + vy * fy;
        row.yawRate_rad_s = w;
    }

    static uint32_t eventsOf(const KobukiSensors_t &s, const KobukiSensors_t &prev)
    {
        return sensorEvents(s, prev);
    }

    const TraceRow &tick()
    {
        TraceRow row{};
        row.tick = ticks;
        row.t_s = static_cast<double>(t_us) / 1e6;
        row.contactObstacle = packetContact;

        // Scripted injections change only what the controller sees, never the physics.
        KobukiSensors_t seen = packet;
        accelerometer_t accel = accelerometer();
        if (!config.injections.empty())
            applyInjections(config.injections, row.t_s, seen, accel);
        row.sensors = seen;

        KsTickResult res{};
        ks_loop_tick(&loop, &seen, accel, &res);
        row.netDistance = res.net_distance;
        row.netAngle = res.net_angle;
        row.accel = res.accel;
        row.leftCmd_mm_s = res.left_mm_s;
        row.rightCmd_mm_s = res.right_mm_s;
        row.baseSpeed_mm_s = res.command.speed_mm_s;
        row.baseRadius_mm = res.command.radius_mm;
        row.faults = res.faults;
        row.state = probe ? probe(probeCtx) : -1;

        double l_mm_s = 0.0, r_mm_s = 0.0;
        ks_drive_to_wheels(res.command, &l_mm_s, &r_mm_s);
        targetL = std::clamp(l_mm_s / 1000.0, -P.maxWheelSpeed_m_s, P.maxWheelSpeed_m_s);
        targetR = std::clamp(r_mm_s / 1000.0, -P.maxWheelSpeed_m_s, P.maxWheelSpeed_m_s);

        const int64_t end = t_us + period_us;
        while (t_us < end) {
            const int64_t until = std::min(end, nextPacket_us);
            const int64_t h = std::min(step_us, until - t_us);
            physicsStep(static_cast<double>(h) / 1e6);
            t_us += h;
            if (t_us == nextPacket_us) {
                samplePacket();
                nextPacket_us += kPacketPeriod_us;
            }
        }

        fillPose(row);
        row.events = eventsOf(row.sensors, last.sensors);
        if (fell)
            row.events |= kEventFell;
        if (res.faults & KS_FAULTS_FATAL)
            row.events |= kEventFault;
        if (res.faults & KS_WARN_ABOVE_MAX)
            row.events |= kEventWarnAboveMax;
        ++ticks;
        last = row;
        return last;
    }

    // ---- hardware in the loop: base-control commands from outside, no controller call ----

    KsBaseControl external{0, 0};

    void applyBaseControl(KsBaseControl cmd)
    {
        external = cmd;
        double l_mm_s = 0.0, r_mm_s = 0.0;
        ks_drive_to_wheels(cmd, &l_mm_s, &r_mm_s);
        targetL = std::clamp(l_mm_s / 1000.0, -P.maxWheelSpeed_m_s, P.maxWheelSpeed_m_s);
        targetR = std::clamp(r_mm_s / 1000.0, -P.maxWheelSpeed_m_s, P.maxWheelSpeed_m_s);
    }

    const TraceRow &stepPacket()
    {
        TraceRow row{};
        row.tick = ticks;
        while (t_us < nextPacket_us) {
            const int64_t h = std::min(step_us, nextPacket_us - t_us);
            physicsStep(static_cast<double>(h) / 1e6);
            t_us += h;
        }
        samplePacket();
        nextPacket_us += kPacketPeriod_us;
        row.t_s = static_cast<double>(t_us) / 1e6;
        row.sensors = packet;
        row.contactObstacle = packetContact;
        row.baseSpeed_mm_s = external.speed_mm_s;
        row.baseRadius_mm = external.radius_mm;
        double l_mm_s = 0.0, r_mm_s = 0.0;
        ks_drive_to_wheels(external, &l_mm_s, &r_mm_s);
        row.leftCmd_mm_s = static_cast<int16_t>(std::lround(l_mm_s));
        row.rightCmd_mm_s = static_cast<int16_t>(std::lround(r_mm_s));
        fillPose(row);
        row.events = eventsOf(row.sensors, last.sensors);
        if (fell)
            row.events |= kEventFell;
        ++ticks;
        last = row;
        return last;
    }
};

namespace {

/**
 * The spare Impl block of this thread. It is freed when the thread ends (a worker thread such as
 * the virtual Kobuki's must not leak it); after that, `closed` sends every block straight back to
 * the allocator, so a Simulation destroyed later (static destruction) never caches into it.
 */
struct SpareBlock {
    void *block = nullptr;
    size_t size = 0;
    bool closed = false;
    ~SpareBlock()
    {
        ::operator delete(block);
        block = nullptr;
        closed = true;
    }
};
thread_local SpareBlock t_spare;

} // namespace

void *Simulation::Impl::operator new(size_t size)
{
    if (!t_spare.closed && t_spare.block && t_spare.size == size) {
        void *p = t_spare.block;
        t_spare.block = nullptr;
        return p;
    }
    return ::operator new(size);
}

void Simulation::Impl::operator delete(void *p, size_t size)
{
    if (!t_spare.closed && !t_spare.block) {
        t_spare.block = p;
        t_spare.size = size;
        return;
    }
    ::operator delete(p);
}

Simulation::Simulation(const WorldDef &world, const SimConfig &config, KsControllerFn controller)
    : m_impl(std::make_unique<Impl>(world, config))
{
    m_impl->setup(controller);
}

Simulation::~Simulation() = default;

const TraceRow &Simulation::tick() { return m_impl->tick(); }

void Simulation::setButton(int button, bool down)
{
    if (button >= 0 && button < 3)
        m_impl->manual[button] = down;
}

void Simulation::setStateProbe(int32_t (*probe)(void *ctx), void *ctx)
{
    m_impl->probe = probe;
    m_impl->probeCtx = ctx;
}

double Simulation::time_s() const { return static_cast<double>(m_impl->t_us) / 1e6; }
uint32_t Simulation::tickCount() const { return m_impl->ticks; }
const WorldDef &Simulation::world() const { return m_impl->world; }
const SimConfig &Simulation::config() const { return m_impl->config; }
const TraceRow &Simulation::lastRow() const { return m_impl->last; }
const RobotParams &Simulation::params() const { return m_impl->P; }
bool Simulation::fell() const { return m_impl->fell; }
Simulation::Stats Simulation::stats() const { return m_impl->stats; }

std::vector<Pose> Simulation::obstaclePoses() const
{
    std::vector<Pose> out;
    out.reserve(m_impl->obstacleBodies.size());
    for (const b2Body *b : m_impl->obstacleBodies)
        out.push_back({b->GetPosition().x, b->GetPosition().y, b->GetAngle()});
    return out;
}

void Simulation::draw(DebugDraw &draw) const
{
    const WorldDef &w = m_impl->world;
    bool moved = false;
    for (const ObstacleDef &o : w.obstacles)
        moved = moved || o.movable;
    if (moved) {
        WorldDef now = w;
        std::vector<Pose> poses = obstaclePoses();
        for (size_t i = 0; i < now.obstacles.size(); ++i) {
            now.obstacles[i].center = {poses[i].x_m, poses[i].y_m};
            now.obstacles[i].yaw_rad = poses[i].yaw_rad;
        }
        drawWorld(now, draw);
    } else {
        drawWorld(w, draw);
    }
    drawRobot(m_impl->P, m_impl->last, draw);
}

void Simulation::applyBaseControl(KsBaseControl cmd) { m_impl->applyBaseControl(cmd); }

const TraceRow &Simulation::stepPacket() { return m_impl->stepPacket(); }

} // namespace ks::sim
