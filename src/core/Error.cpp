#include "core/Error.hpp"

#include <fmt/format.h>

namespace blastsph {

// "FILE:LINE: key 'KEY': MESSAGE", without the line or the key when they are not known.
// (fmt rather than string concatenation: GCC 12's -Wrestrict misfires on `":" + std::to_string(line)`
// at -O2, GCC bug 105329.)
static std::string format(const std::string& file, long line, const std::string& key,
                          const std::string& msg) {
    std::string s = file;
    if (line > 0) s += fmt::format(":{}", line);
    if (!key.empty()) s += fmt::format(": key '{}'", key);
    return fmt::format("{}: {}", s, msg);
}

InputError::InputError(const std::string& file, long line, const std::string& key,
                       const std::string& msg)
    : std::runtime_error(format(file, line, key, msg)), file_(file), line_(line), key_(key) {}

}  // namespace blastsph
