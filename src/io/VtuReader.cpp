#include "io/VtuReader.hpp"

#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace blastsph {

namespace {

std::vector<unsigned char> base64Decode(const std::string& in) {
    static int table[256];
    static bool init = false;
    if (!init) {
        for (int& t : table) t = -1;
        const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        for (int i = 0; i < 64; ++i) table[static_cast<unsigned char>(a[i])] = i;
        init = true;
    }
    std::vector<unsigned char> out;
    int buf = 0, bits = 0;
    for (unsigned char ch : in) {
        if (ch == '=') break;
        const int v = table[ch];
        if (v < 0) continue;  // whitespace
        buf = (buf << 6) | v;
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(static_cast<unsigned char>((buf >> bits) & 0xFF));
        }
    }
    return out;
}

std::string attribute(const std::string& tag, const std::string& name) {
    const std::string key = name + "=\"";
    const auto p = tag.find(key);
    if (p == std::string::npos) return {};
    const auto q = tag.find('"', p + key.size());
    return tag.substr(p + key.size(), q - p - key.size());
}

/// NumberOfComponents of a data array (1 when absent): a positive integer, else an error naming the file.
int componentsOf(const std::filesystem::path& path, const std::string& tag, const std::string& name) {
    const std::string nc = attribute(tag, "NumberOfComponents");
    if (nc.empty()) return 1;
    int value = 0;
    const auto [end, ec] = std::from_chars(nc.data(), nc.data() + nc.size(), value);
    if (ec != std::errc() || end != nc.data() + nc.size() || value < 1)
        throw std::runtime_error(path.string() + ": data array '" + name + "' has NumberOfComponents=\"" + nc +
                                 "\", not a positive integer");
    return value;
}

/// Every array fits the points: 3 coordinates a point, NumberOfComponents values a point in each field.
void checkSizes(const std::filesystem::path& path, const VtuData& d) {
    if (d.points.empty()) throw std::runtime_error(path.string() + ": no points");
    if (d.points.size() % 3)
        throw std::runtime_error(path.string() + fmt::format(": the Points array holds {} values, not 3 a point", d.points.size()));
    const std::size_t n = d.numPoints();
    for (const auto& [name, values] : d.fields) {
        const std::size_t expected = n * static_cast<std::size_t>(d.components.at(name));
        if (values.size() != expected)
            throw std::runtime_error(path.string() + fmt::format(": data array '{}' holds {} values, not {} ({} points x {} "
                                                                 "components)", name, values.size(), expected, n,
                                                                 d.components.at(name)));
    }
}

}  // namespace

VtuData readVtu(const std::filesystem::path& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw std::runtime_error(path.string() + ": is a directory, not a VTU file");
    std::ifstream f(path, std::ios::binary);
    if (!f) throw std::runtime_error(path.string() + ": cannot open");
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string text = ss.str();
    if (text.find("header_type=\"UInt64\"") == std::string::npos || text.find("LittleEndian") == std::string::npos)
        throw std::runtime_error(path.string() + ": not a blastsph VTU (UInt64 header, little-endian expected)");
    // A complete file ends with </VTKFile>: a file cut short is damaged, not a smaller snapshot.
    const std::string closing = "</VTKFile>";
    const auto last = text.find_last_not_of(" \t\r\n");
    if (last == std::string::npos || last + 1 < closing.size() ||
        text.compare(last + 1 - closing.size(), closing.size(), closing) != 0)
        throw std::runtime_error(path.string() + ": truncated (it does not end with </VTKFile>)");
    VtuData d;
    std::size_t pos = 0;
    for (;;) {
        const auto open = text.find("<DataArray", pos);
        if (open == std::string::npos) break;
        const auto close = text.find('>', open);
        const auto end = text.find("</DataArray>", close);
        if (close == std::string::npos || end == std::string::npos) throw std::runtime_error(path.string() + ": truncated XML");
        const std::string tag = text.substr(open, close - open);
        pos = end;
        if (attribute(tag, "type") != "Float64") continue;
        const std::string name = attribute(tag, "Name");
        const std::vector<unsigned char> raw = base64Decode(text.substr(close + 1, end - close - 1));
        std::uint64_t bytes = 0;
        if (raw.size() >= 8) std::memcpy(&bytes, raw.data(), 8);
        if (raw.size() < 8 || bytes > raw.size() - 8 || bytes % 8)  // (bytes + 8 could overflow)
            throw std::runtime_error(path.string() + ": bad data array " + name + " (its byte count does not fit its data)");
        std::vector<double> values(bytes / 8);
        std::memcpy(values.data(), raw.data() + 8, bytes);
        const int components = componentsOf(path, tag, name);
        if (name == "TimeValue") d.time = values.empty() ? 0 : values[0];
        else if (name == "Points") {
            if (components != 3) throw std::runtime_error(path.string() + ": the Points array must have 3 components");
            d.points = std::move(values);
        }
        else {
            d.components[name] = components;
            d.fields[name] = std::move(values);
        }
    }
    checkSizes(path, d);
    // The Piece's NumberOfPoints must be the count the arrays hold.
    const auto piece = text.find("<Piece");
    const std::string declared = piece == std::string::npos ? std::string() : attribute(text.substr(piece, text.find('>', piece) - piece), "NumberOfPoints");
    std::size_t count = 0;
    const auto [end, perr] = std::from_chars(declared.data(), declared.data() + declared.size(), count);
    if (declared.empty() || perr != std::errc() || end != declared.data() + declared.size() || count != d.numPoints())
        throw std::runtime_error(path.string() + fmt::format(": the Piece's NumberOfPoints=\"{}\" is not the {} points its "
                                                             "arrays hold", declared, d.numPoints()));
    return d;
}

}  // namespace blastsph
