// Minimal JSON object writer for summary.json and fragment reports (numbers written in shortest
// round-trip form; strings escaped). Not a parser.
#pragma once
#include <string>
#include <vector>

namespace blastsph {

class JsonObject {
public:
    JsonObject& add(const std::string& key, double value);
    JsonObject& add(const std::string& key, long value);
    JsonObject& add(const std::string& key, const std::string& value);
    JsonObject& add(const std::string& key, const char* value) { return add(key, std::string(value)); }
    JsonObject& add(const std::string& key, bool value);
    JsonObject& add(const std::string& key, const std::vector<double>& values);
    JsonObject& add(const std::string& key, const std::vector<bool>& values);
    JsonObject& add(const std::string& key, const JsonObject& child);
    std::string str(int indent = 0) const;

private:
    std::vector<std::pair<std::string, std::string>> items_;  // key, already-encoded value
    std::vector<std::pair<std::string, JsonObject>> children_;
    std::vector<int> order_;  // >= 0: items_, < 0: children_ (-(i+1))
};

std::string jsonEscape(const std::string& s);

}  // namespace blastsph
