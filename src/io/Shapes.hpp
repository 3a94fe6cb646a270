// Geometric regions that particles are placed in: segment (1D), box, disc (2D circle), sphere,
// cylinder (3D: along z from center, z_min, z_max, or along any axis from start to end), and the set
// operations union and difference (first minus the rest).
// Read from inline TOML tables: { type = "box", min = [..], max = [..] },
// { type = "difference", of = [ {...}, {...} ] }.
#pragma once
#include <vector>

#include "core/Dim.hpp"
#include "io/TomlTable.hpp"

namespace blastsph {

struct Shape {
    enum class Type { Segment, Box, Disc, Sphere, Cylinder, Union, Difference };
    Type type = Type::Box;
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  ///< segment / box corners; cylinder: the centres of its end discs
    Vec3 center = Vec3::Zero();  ///< disc / sphere centre
    double radius = 0;
    std::vector<Shape> children;

    bool contains(const Vec3& p) const;
    /// Axis-aligned bounds (lo, hi) covering the shape.
    void bounds(Vec3& lo, Vec3& hi) const;
};

/// Read a shape from a TOML table; `dim` is the case's dimension (checked against the type).
Shape readShape(const TomlTable& t, int dim);

}  // namespace blastsph
