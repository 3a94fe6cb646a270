#include "io/Json.hpp"

#include <cmath>
#include <fmt/format.h>

namespace blastsph {

std::string jsonEscape(const std::string& s) {
    std::string out = "\"";
    for (char ch : s) {
        switch (ch) {
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\n': out += "\\n"; break;
            case '\t': out += "\\t"; break;
            default:
                if (static_cast<unsigned char>(ch) < 0x20) out += fmt::format("\\u{:04x}", ch);
                else out += ch;
        }
    }
    return out + "\"";
}

static std::string number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

JsonObject& JsonObject::add(const std::string& key, double value) {
    order_.push_back(static_cast<int>(items_.size()));
    items_.emplace_back(key, number(value));
    return *this;
}
JsonObject& JsonObject::add(const std::string& key, long value) {
    order_.push_back(static_cast<int>(items_.size()));
    items_.emplace_back(key, std::to_string(value));
    return *this;
}
JsonObject& JsonObject::add(const std::string& key, const std::string& value) {
    order_.push_back(static_cast<int>(items_.size()));
    items_.emplace_back(key, jsonEscape(value));
    return *this;
}
JsonObject& JsonObject::add(const std::string& key, bool value) {
    order_.push_back(static_cast<int>(items_.size()));
    items_.emplace_back(key, value ? "true" : "false");
    return *this;
}
JsonObject& JsonObject::add(const std::string& key, const std::vector<double>& values) {
    std::string s = "[";
    for (std::size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + number(values[i]);
    order_.push_back(static_cast<int>(items_.size()));
    items_.emplace_back(key, s + "]");
    return *this;
}
JsonObject& JsonObject::add(const std::string& key, const std::vector<bool>& values) {
    std::string s = "[";
    for (std::size_t i = 0; i < values.size(); ++i) s += std::string(i ? ", " : "") + (values[i] ? "true" : "false");
    order_.push_back(static_cast<int>(items_.size()));
    items_.emplace_back(key, s + "]");
    return *this;
}
JsonObject& JsonObject::add(const std::string& key, const JsonObject& child) {
    order_.push_back(-static_cast<int>(children_.size()) - 1);
    children_.emplace_back(key, child);
    return *this;
}

std::string JsonObject::str(int indent) const {
    const std::string pad(indent + 2, ' ');
    std::string s = "{\n";
    for (std::size_t i = 0; i < order_.size(); ++i) {
        const int o = order_[i];
        if (o >= 0) s += pad + jsonEscape(items_[o].first) + ": " + items_[o].second;
        else s += pad + jsonEscape(children_[-o - 1].first) + ": " + children_[-o - 1].second.str(indent + 2);
        s += i + 1 < order_.size() ? ",\n" : "\n";
    }
    return s + std::string(indent, ' ') + "}";
}

}  // namespace blastsph
