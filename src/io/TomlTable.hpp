// Checked access to one TOML table of a case or data file.
// Every accessor records the key as used and echoes the value it returns (given or default) into
// an "echo" table, from which used_parameters.toml is written (as SWIFT's used_parameters.yml).
// finish() rejects keys that were never read. Every error names the file, the line and the key.
#pragma once
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/Dim.hpp"
#include "core/Error.hpp"

namespace blastsph {

class TomlTable {
public:
    /// `path` is the dotted location of this table in the file (for messages), e.g. "material[1]".
    TomlTable(const toml::table& table, std::string file, std::string path, toml::table* echo);

    bool has(std::string_view key) const;
    bool read(std::string_view key) const;  ///< some accessor has read the key
    /// The reader has asked about the key: read it, or asked whether the table has it.
    bool asked(std::string_view key) const;
    /// The keys of the table no accessor has read (in the table's order).
    std::vector<std::string> unreadKeys() const;
    double number(std::string_view key) const;
    double number(std::string_view key, double fallback) const;
    double positive(std::string_view key) const;                 ///< required, > 0
    double positive(std::string_view key, double fallback) const;
    double nonNegative(std::string_view key, double fallback) const;
    long integer(std::string_view key, long fallback) const;
    bool boolean(std::string_view key, bool fallback) const;
    std::string string(std::string_view key) const;
    std::string string(std::string_view key, const std::string& fallback) const;
    /// A point or vector: a number (1D) or an array of `dim` numbers; padded to 3 with zeros.
    Vec3 vector(std::string_view key, int dim) const;
    Vec3 vector(std::string_view key, int dim, const Vec3& fallback) const;
    std::vector<double> numbers(std::string_view key, std::vector<double> fallback) const;
    /// Sub-table (required / optional).
    TomlTable table(std::string_view key) const;
    std::optional<TomlTable> optionalTable(std::string_view key) const;
    /// Array of tables ([[key]]); empty if absent.
    std::vector<TomlTable> tables(std::string_view key) const;
    /// An inline table or array element given directly (for nested shapes).
    std::vector<TomlTable> tableArray(std::string_view key) const;

    /// Echo each of `values` whose key has no echo yet (the parameters a data file gave a table).
    void echoAbsent(const toml::table& values) const;
    /// Take a key out of the echo (one whose meaning the echo now carries otherwise).
    void unecho(std::string_view key) const;

    /// Throw for any key that no accessor has read.
    void finish() const;
    [[noreturn]] void fail(std::string_view key, const std::string& message) const;
    /// fail() for a required key that is absent, naming an unread key of this table that looks
    /// like a misspelling of it (at that key's line).
    [[noreturn]] void failMissing(std::string_view key, const std::string& message) const;
    long line(std::string_view key) const;  ///< line of the key (or of the table if absent)
    long line() const;
    const std::string& file() const { return file_; }
    std::string qualified(std::string_view key) const;

private:
    const toml::node* node(std::string_view key) const;
    const toml::node& required(std::string_view key) const;
    void echo(std::string_view key, toml::node&& value) const;

    const toml::table* table_;
    std::string file_;
    std::string path_;
    toml::table* echo_;
    std::shared_ptr<std::set<std::string>> used_;
    std::shared_ptr<std::set<std::string>> asked_;  ///< the keys has() was asked of (asked() adds used_)
};

/// Parse a TOML file; syntax errors become InputError with file and line.
toml::table parseTomlFile(const std::string& file);

}  // namespace blastsph
