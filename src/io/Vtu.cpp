// VTK XML UnstructuredGrid (.vtu) and collection (.pvd) writers, see Vtu.hpp.
// Format reference: VTK File Formats, XML file formats (UnstructuredGrid, Collection).
#include "io/Vtu.hpp"

#include "io/AtomicFile.hpp"

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace blastsph {
namespace {

constexpr const char* kByteOrder =
    std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
constexpr std::uint8_t kVtkVertex = 1;

// Appends the base64 encoding (RFC 4648, with padding) of `bytes` to `out`.
void appendBase64(std::string& out, const std::string& bytes) {
    static constexpr char tbl[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const auto* s = reinterpret_cast<const unsigned char*>(bytes.data());
    const std::size_t n = bytes.size();
    out.reserve(out.size() + 4 * ((n + 2) / 3));
    std::size_t i = 0;
    for (; i + 2 < n; i += 3) {
        const std::uint32_t v = (s[i] << 16) | (s[i + 1] << 8) | s[i + 2];
        out += tbl[(v >> 18) & 63];
        out += tbl[(v >> 12) & 63];
        out += tbl[(v >> 6) & 63];
        out += tbl[v & 63];
    }
    if (i < n) {
        const std::uint32_t v = (s[i] << 16) | (i + 1 < n ? s[i + 1] << 8 : 0);
        out += tbl[(v >> 18) & 63];
        out += tbl[(v >> 12) & 63];
        out += i + 1 < n ? tbl[(v >> 6) & 63] : '=';
        out += '=';
    }
}

// Escapes a string for use inside a double-quoted XML attribute.
std::string xmlEscape(std::string_view s) {
    std::string r;
    for (char c : s) {
        switch (c) {
            case '&': r += "&amp;"; break;
            case '<': r += "&lt;"; break;
            case '>': r += "&gt;"; break;
            case '"': r += "&quot;"; break;
            default: r += c;
        }
    }
    return r;
}

std::string xmlUnescape(std::string_view s) {
    std::string r;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '&') {
            static constexpr std::pair<std::string_view, char> ents[] = {
                {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
            bool done = false;
            for (const auto& [e, c] : ents) {
                if (s.substr(i, e.size()) == e) {
                    r += c;
                    i += e.size() - 1;
                    done = true;
                    break;
                }
            }
            if (done) continue;
        }
        r += s[i];
    }
    return r;
}

// Appends one inline binary DataArray: base64(UInt64 byte count + raw values), one stream.
template <class T>
void appendDataArray(std::string& out, std::string_view type, std::string_view name,
                     int components, const T* values, std::size_t count,
                     std::string_view extraAttrs = {}) {
    std::string raw(sizeof(std::uint64_t) + count * sizeof(T), '\0');
    const std::uint64_t nbytes = count * sizeof(T);
    std::memcpy(raw.data(), &nbytes, sizeof nbytes);
    if (count > 0) std::memcpy(raw.data() + sizeof nbytes, values, count * sizeof(T));

    out += fmt::format("        <DataArray type=\"{}\"", type);
    if (!name.empty()) out += fmt::format(" Name=\"{}\"", xmlEscape(name));
    out += fmt::format(" NumberOfComponents=\"{}\"{} format=\"binary\">\n          ", components,
                       extraAttrs);
    appendBase64(out, raw);
    out += "\n        </DataArray>\n";
}

}  // namespace

void writeVtu(const std::filesystem::path& path, const std::vector<std::array<double, 3>>& points,
              const std::vector<VtuField>& pointData, double time) {
    const std::size_t n = points.size();
    for (const VtuField& f : pointData) {
        if (f.components < 1 || f.data.size() != static_cast<std::size_t>(f.components) * n)
            throw std::invalid_argument(fmt::format(
                "writeVtu '{}': field '{}' has {} values, expected {} components x {} points",
                path.string(), f.name, f.data.size(), f.components, n));
    }

    std::string out;
    out += "<?xml version=\"1.0\"?>\n";
    out += fmt::format(
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"{}\" "
        "header_type=\"UInt64\">\n",
        kByteOrder);
    out += "  <UnstructuredGrid>\n";
    out += "    <FieldData>\n";
    appendDataArray(out, "Float64", "TimeValue", 1, &time, 1, " NumberOfTuples=\"1\"");
    out += "    </FieldData>\n";
    out += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);

    out += "      <PointData>\n";
    for (const VtuField& f : pointData)
        appendDataArray(out, "Float64", f.name, f.components, f.data.data(), f.data.size());
    out += "      </PointData>\n";

    out += "      <Points>\n";
    appendDataArray(out, "Float64", "Points", 3, points.empty() ? nullptr : points[0].data(),
                    3 * n);
    out += "      </Points>\n";

    std::vector<std::int64_t> connectivity(n), offsets(n);
    for (std::size_t i = 0; i < n; ++i) {
        connectivity[i] = static_cast<std::int64_t>(i);
        offsets[i] = static_cast<std::int64_t>(i + 1);
    }
    const std::vector<std::uint8_t> types(n, kVtkVertex);
    out += "      <Cells>\n";
    appendDataArray(out, "Int64", "connectivity", 1, connectivity.data(), n);
    appendDataArray(out, "Int64", "offsets", 1, offsets.data(), n);
    appendDataArray(out, "UInt8", "types", 1, types.data(), n);
    out += "      </Cells>\n";
    out += "    </Piece>\n";
    out += "  </UnstructuredGrid>\n";
    out += "</VTKFile>\n";

    writeFileAtomically(path, out);
}

PvdSeries::PvdSeries(std::filesystem::path pvdPath) : path_(std::move(pvdPath)) {}

void PvdSeries::add(double time, const std::string& relativeFile) {
    entries_.emplace_back(time, relativeFile);
    save();
}

void PvdSeries::truncateAfter(double time, const std::function<bool(const std::string&)>& dropFile) {
    const std::size_t before = entries_.size();
    std::erase_if(entries_, [&](const auto& e) { return e.first > time || (dropFile && dropFile(e.second)); });
    if (entries_.size() != before) save();
}

void PvdSeries::save() const {
    std::string out;
    out += "<?xml version=\"1.0\"?>\n";
    out += fmt::format("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"{}\">\n",
                       kByteOrder);
    out += "  <Collection>\n";
    for (const auto& [t, file] : entries_)
        out += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t,
                           xmlEscape(file));
    out += "  </Collection>\n";
    out += "</VTKFile>\n";
    writeFileAtomically(path_, out);
}

void PvdSeries::load() {
    std::ifstream in(path_, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read PVD file '" + path_.string() + "'");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();

    auto bad = [&](const std::string& why) {
        return std::runtime_error("malformed PVD file '" + path_.string() + "': " + why);
    };
    // Value of attribute `name` inside the tag text `tag`.
    auto attr = [&](std::string_view tag, std::string_view name) -> std::string_view {
        std::string key(1, ' ');
        key.append(name).append("=\"");
        const std::size_t p = tag.find(key);
        if (p == std::string_view::npos) throw bad("DataSet without " + std::string(name));
        const std::size_t b = p + key.size();
        const std::size_t e = tag.find('"', b);
        if (e == std::string_view::npos) throw bad("unterminated attribute " + std::string(name));
        return tag.substr(b, e - b);
    };

    if (text.find("type=\"Collection\"") == std::string::npos) throw bad("not a VTK Collection");
    std::vector<std::pair<double, std::string>> loaded;
    for (std::size_t pos = text.find("<DataSet"); pos != std::string::npos;
         pos = text.find("<DataSet", pos + 1)) {
        const std::size_t end = text.find('>', pos);
        if (end == std::string::npos) throw bad("unterminated DataSet tag");
        const std::string_view tag = std::string_view(text).substr(pos, end - pos);
        const std::string_view ts = attr(tag, "timestep");
        double t = 0.0;
        const auto [ptr, ec] = std::from_chars(ts.data(), ts.data() + ts.size(), t);
        if (ec != std::errc() || ptr != ts.data() + ts.size())
            throw bad("bad timestep \"" + std::string(ts) + "\"");
        loaded.emplace_back(t, xmlUnescape(attr(tag, "file")));
    }
    entries_ = std::move(loaded);
}

}  // namespace blastsph
