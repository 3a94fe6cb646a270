// ParaView output: VTK XML UnstructuredGrid (.vtu) files for particles, one VTK_VERTEX cell per
// point, and a .pvd collection listing the files of a time series.
// Format reference: "VTK File Formats", XML file formats section (VTK User's Guide / Kitware
// docs, https://docs.vtk.org/en/latest/design_documents/VTKFileFormats.html).
// Data arrays are inline format="binary": base64 of (UInt64 byte count + raw Float64/Int64/UInt8
// data in host byte order), encoded as one stream, as VTK itself writes them.
#pragma once
#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace blastsph {

/// One point-data array. data.size() == components * nPoints, tuple-major. components: 1 (scalar),
/// 3 (vector; pad 1D/2D with zeros) or 9 (tensor, row-major 3x3).
struct VtuField {
    std::string name;
    int components;
    std::vector<double> data;
};

/// Writes a .vtu with the given points (one vertex cell each) and point data, atomically
/// (writeFileAtomically). The time is stored as FieldData array "TimeValue".
/// Throws std::invalid_argument if a field's size does not match, std::runtime_error on I/O failure.
void writeVtu(const std::filesystem::path& path, const std::vector<std::array<double, 3>>& points,
              const std::vector<VtuField>& pointData, double time);

/// ParaView .pvd collection (time series). Entries are (time, file path relative to the .pvd's
/// directory). Times are written in shortest round-trip form, so load() returns them exactly.
class PvdSeries {
public:
    explicit PvdSeries(std::filesystem::path pvdPath);
    /// Appends an entry and rewrites the .pvd atomically.
    void add(double time, const std::string& relativeFile);
    /// Replaces the entries by those of the existing .pvd (as written by this class), for restarts.
    /// Throws std::runtime_error if the file cannot be read or parsed.
    void load();
    /// Drops entries with time > `time`, and those whose file `dropFile` (when given) names
    /// (restart without duplicates); rewrites the .pvd if any were dropped.
    void truncateAfter(double time, const std::function<bool(const std::string&)>& dropFile = nullptr);
    const std::vector<std::pair<double, std::string>>& entries() const { return entries_; }

private:
    void save() const;
    std::filesystem::path path_;
    std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace blastsph
