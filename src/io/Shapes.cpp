#include "io/Shapes.hpp"

#include <fmt/format.h>
#include <utility>

namespace blastsph {

// A point on a round shape's rim is inside (README), also where rounding puts a lattice point on
// it a hair outside: the squared radius is widened by 1e-9 of itself, 5e-10 of the radius (a
// review's disc at (0.5, 0.5) mm of radius 5 mm on a 1 mm lattice kept 2 of its 4 rim points on the
// axes, an asymmetric charge of 79 particles instead of 81).
static double rimSquared(double radius) { return radius * radius * (1 + 1e-9); }

bool Shape::contains(const Vec3& p) const {
    switch (type) {
        case Type::Segment:
        case Type::Box:
            return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
        case Type::Disc:
            return (p.head<2>() - center.head<2>()).squaredNorm() <= rimSquared(radius);
        case Type::Sphere:
            return (p - center).squaredNorm() <= rimSquared(radius);
        case Type::Cylinder: {
            if (lo.head<2>() == hi.head<2>())  // along z: the same arithmetic as before inclined axes
                return (p.head<2>() - lo.head<2>()).squaredNorm() <= rimSquared(radius) && p.z() >= lo.z() &&
                       p.z() <= hi.z();
            const Vec3 d = hi - lo, r = p - lo;
            const double t = r.dot(d) / d.squaredNorm();  // position along the axis, 0 at start, 1 at end
            return t >= 0.0 && t <= 1.0 && (r - t * d).squaredNorm() <= rimSquared(radius);
        }
        case Type::Union:
            for (const auto& c : children)
                if (c.contains(p)) return true;
            return false;
        case Type::Difference:
            if (!children.front().contains(p)) return false;
            for (std::size_t i = 1; i < children.size(); ++i)
                if (children[i].contains(p)) return false;
            return true;
    }
    return false;
}

void Shape::bounds(Vec3& l, Vec3& h) const {
    switch (type) {
        case Type::Segment:
        case Type::Box: l = lo; h = hi; return;
        case Type::Disc:
            l = center - Vec3(radius, radius, 0);
            h = center + Vec3(radius, radius, 0);
            return;
        case Type::Sphere:
            l = center - Vec3::Constant(radius);
            h = center + Vec3::Constant(radius);
            return;
        case Type::Cylinder: {
            // the end discs' extent: radius * sqrt(1 - e_k^2) along axis k, e the unit axis
            const Vec3 e = (hi - lo).normalized();
            const Vec3 reach = radius * (Vec3::Ones() - e.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
            l = lo.cwiseMin(hi) - reach;
            h = lo.cwiseMax(hi) + reach;
            return;
        }
        case Type::Union: {
            l = Vec3::Constant(1e300);
            h = Vec3::Constant(-1e300);
            for (const auto& c : children) {
                Vec3 cl, ch;
                c.bounds(cl, ch);
                l = l.cwiseMin(cl);
                h = h.cwiseMax(ch);
            }
            return;
        }
        case Type::Difference: children.front().bounds(l, h); return;
    }
}

Shape readShape(const TomlTable& t, int dim) {
    Shape s;
    const std::string type = t.string("type");
    auto needDim = [&](int d, const char* name) {
        if (dim != d) t.fail("type", fmt::format("shape '{}' needs dimension {} (the case has {})", name, d, dim));
    };
    if (type == "segment") {
        needDim(1, "segment");
        s.type = Shape::Type::Segment;
        s.lo = t.vector("min", 1);
        s.hi = t.vector("max", 1);
    } else if (type == "box") {
        s.type = Shape::Type::Box;
        s.lo = t.vector("min", dim);
        s.hi = t.vector("max", dim);
    } else if (type == "disc") {
        needDim(2, "disc");
        s.type = Shape::Type::Disc;
        s.center = t.vector("center", 2);
        s.radius = t.positive("radius");
    } else if (type == "sphere") {
        needDim(3, "sphere");
        s.type = Shape::Type::Sphere;
        s.center = t.vector("center", 3);
        s.radius = t.positive("radius");
    } else if (type == "cylinder") {
        needDim(3, "cylinder");
        s.type = Shape::Type::Cylinder;
        if (t.has("start") || t.has("end")) {  // any axis: the centres of its two end discs
            for (const char* k : {"center", "z_min", "z_max"})
                if (t.has(k))
                    t.fail(k, "a cylinder is given either by 'start' and 'end' (any axis) or by 'center', 'z_min' "
                              "and 'z_max' (along z), not both");
            s.lo = t.vector("start", 3);
            s.hi = t.vector("end", 3);
            if (s.lo == s.hi) t.fail("end", "must differ from 'start' (the cylinder's axis runs from one to the other)");
            if (s.lo.head<2>() == s.hi.head<2>() && s.lo.z() > s.hi.z()) std::swap(s.lo, s.hi);  // along z: lo below
        } else {
            const Vec3 c = t.vector("center", 2);
            s.lo = Vec3(c.x(), c.y(), t.number("z_min"));
            s.hi = Vec3(c.x(), c.y(), t.number("z_max"));
            if (!(s.hi.z() > s.lo.z())) t.fail("z_max", "must be greater than 'z_min'");
        }
        s.radius = t.positive("radius");
    } else if (type == "union" || type == "difference") {
        s.type = type == "union" ? Shape::Type::Union : Shape::Type::Difference;
        for (const auto& c : t.tableArray("of")) s.children.push_back(readShape(c, dim));
        if (s.children.size() < 2) t.fail("of", "needs at least two shapes");
    } else {
        t.fail("type", "unknown shape '" + type + "' (segment, box, disc, sphere, cylinder, union, difference)");
    }
    if ((s.type == Shape::Type::Box || s.type == Shape::Type::Segment) && !(s.hi.array() > s.lo.array()).head(dim).all())
        t.fail("max", "must be greater than 'min' in every direction");
    t.finish();
    return s;
}

}  // namespace blastsph
