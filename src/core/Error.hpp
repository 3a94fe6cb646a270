// Error types. InputError carries the file, line and key of a bad case-file entry so that every
// message names them (developers' brief: "Bad input gets a clear error").
#pragma once
#include <stdexcept>
#include <string>

namespace blastsph {

/// An error in user input (case file or data file). what() is the full message.
class InputError : public std::runtime_error {
public:
    InputError(const std::string& file, long line, const std::string& key, const std::string& msg);
    const std::string& file() const { return file_; }
    long line() const { return line_; }
    const std::string& key() const { return key_; }

private:
    std::string file_;
    long line_;
    std::string key_;
};

/// The simulation became unphysical (NaN, negative density, runaway velocity).
class BlowUpError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace blastsph
