#include "io/VtuReader.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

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

}  // namespace

VtuData readVtu(const std::filesystem::path& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw std::runtime_error(path.string() + ": cannot open");
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string text = ss.str();
    if (text.find("header_type=\"UInt64\"") == std::string::npos || text.find("LittleEndian") == std::string::npos)
        throw std::runtime_error(path.string() + ": not a blastsph VTU (UInt64 header, little-endian expected)");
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
        const std::vector<unsigned char> raw = base64Decode(text.substr(close + 1, end - close - 1));
        if (raw.size() < 8) throw std::runtime_error(path.string() + ": bad data array " + attribute(tag, "Name"));
        std::uint64_t bytes;
        std::memcpy(&bytes, raw.data(), 8);
        if (bytes + 8 > raw.size() || bytes % 8) throw std::runtime_error(path.string() + ": bad data array " + attribute(tag, "Name"));
        std::vector<double> values(bytes / 8);
        std::memcpy(values.data(), raw.data() + 8, bytes);
        const std::string name = attribute(tag, "Name");
        const std::string nc = attribute(tag, "NumberOfComponents");
        if (name == "TimeValue") d.time = values.empty() ? 0 : values[0];
        else if (name == "Points") d.points = std::move(values);
        else {
            d.components[name] = nc.empty() ? 1 : std::stoi(nc);
            d.fields[name] = std::move(values);
        }
    }
    if (d.points.empty()) throw std::runtime_error(path.string() + ": no points");
    return d;
}

}  // namespace blastsph
