#include "core/Error.hpp"

namespace blastsph {

static std::string format(const std::string& file, long line, const std::string& key,
                          const std::string& msg) {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    if (!key.empty()) s += ": key '" + key + "'";
    return s + ": " + msg;
}

InputError::InputError(const std::string& file, long line, const std::string& key,
                       const std::string& msg)
    : std::runtime_error(format(file, line, key, msg)), file_(file), line_(line), key_(key) {}

}  // namespace blastsph
