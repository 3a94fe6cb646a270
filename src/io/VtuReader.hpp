// Reads back the Float64 arrays of a .vtu written by writeVtu (inline base64 "binary" arrays with
// a UInt64 byte-count header, little-endian). Not a general VTK reader: it is what
// `blastsph fragments` needs to analyse a snapshot.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace blastsph {

struct VtuData {
    double time = 0;
    std::vector<double> points;                          ///< 3 per point
    std::map<std::string, std::vector<double>> fields;   ///< point data by name
    std::map<std::string, int> components;
    std::size_t numPoints() const { return points.size() / 3; }
};

/// Throws std::runtime_error naming the file on anything it cannot read: a directory, a data array
/// whose byte count or NumberOfComponents is not valid, Points not 3 values a point, a field not
/// NumberOfComponents values a point.
VtuData readVtu(const std::filesystem::path& path);

}  // namespace blastsph
