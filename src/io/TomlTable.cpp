#include "io/TomlTable.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fmt/format.h>

#include "core/EditDistance.hpp"

namespace blastsph {

TomlTable::TomlTable(const toml::table& table, std::string file, std::string path, toml::table* echo)
    : table_(&table), file_(std::move(file)), path_(std::move(path)), echo_(echo),
      used_(std::make_shared<std::set<std::string>>()), asked_(std::make_shared<std::set<std::string>>()) {}

std::string TomlTable::qualified(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

long TomlTable::line() const { return static_cast<long>(table_->source().begin.line); }

long TomlTable::line(std::string_view key) const {
    if (auto* n = table_->get(key)) return static_cast<long>(n->source().begin.line);
    return line();
}

void TomlTable::fail(std::string_view key, const std::string& message) const {
    throw InputError(file_, line(key), qualified(key), message);
}

const toml::node* TomlTable::node(std::string_view key) const {
    used_->insert(std::string(key));
    return table_->get(key);
}

// Close enough to be a misspelling: one edit for keys of 3 or 4 letters, two for keys of 5 or more
// ("min" and "max" are two apart and both legitimate). Keys of one or two letters (the JWL set's
// A, B, E, the rock's E and nu) are each one edit from every other: only a difference of case
// ("e" for "E") or one character added or dropped at the end ("Ee" or "E0" for "E", "nuu" for
// "nu") counts there.
static bool looksLikeMisspelling(std::string_view a, std::string_view b) {
    if (a == b) return false;
    const std::size_t shorter = std::min(a.size(), b.size());
    if (shorter < 3) {
        const auto sameLetter = [](char x, char y) {
            return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
        };
        const std::size_t longer = std::max(a.size(), b.size());
        return (longer == shorter || longer == shorter + 1) &&
               std::equal(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(shorter), b.begin(), sameLetter);
    }
    return editDistance(a, b) <= (shorter >= 5 ? 2u : 1u);
}

void TomlTable::failMissing(std::string_view key, const std::string& message) const {
    // A misspelt key is never read, so without this the user hears only of the key it should have
    // been: name the unread key that looks like it.
    for (auto&& [k, v] : *table_) {
        const std::string given(k.str());
        if (used_->count(given) || !looksLikeMisspelling(given, key)) continue;
        throw InputError(file_, static_cast<long>(v.source().begin.line), qualified(key),
                         fmt::format("{}; is '{}' on this line a misspelling of it?", message, given));
    }
    fail(key, message);
}

const toml::node& TomlTable::required(std::string_view key) const {
    const toml::node* n = node(key);
    if (!n) failMissing(key, "missing required key");
    return *n;
}

void TomlTable::echo(std::string_view key, toml::node&& value) const {
    if (!echo_) return;
    echo_->insert_or_assign(key, std::move(value));
}

void TomlTable::echoAbsent(const toml::table& values) const {
    if (!echo_) return;
    for (const auto& [k, v] : values)
        if (!echo_->contains(k.str())) echo_->insert(k.str(), v);
}

void TomlTable::unecho(std::string_view key) const {
    if (echo_) echo_->erase(key);
}

bool TomlTable::has(std::string_view key) const {
    asked_->insert(std::string(key));
    return table_->contains(key);
}

bool TomlTable::read(std::string_view key) const { return used_->count(std::string(key)) > 0; }

bool TomlTable::asked(std::string_view key) const { return read(key) || asked_->count(std::string(key)) > 0; }

std::vector<std::string> TomlTable::unreadKeys() const {
    std::vector<std::string> keys;
    for (auto&& [k, v] : *table_)
        if (!read(k.str())) keys.emplace_back(k.str());
    return keys;
}

static double asNumber(const TomlTable& t, std::string_view key, const toml::node& n) {
    if (auto v = n.value<double>()) {
        if (!std::isfinite(*v)) t.fail(key, "must be a finite number");
        return *v;
    }
    t.fail(key, "must be a number");
}

double TomlTable::number(std::string_view key) const {
    const double v = asNumber(*this, key, required(key));
    echo(key, toml::value<double>(v));
    return v;
}

double TomlTable::number(std::string_view key, double fallback) const {
    const toml::node* n = node(key);
    const double v = n ? asNumber(*this, key, *n) : fallback;
    echo(key, toml::value<double>(v));
    return v;
}

double TomlTable::positive(std::string_view key) const {
    const double v = number(key);
    if (!(v > 0)) fail(key, fmt::format("must be positive (got {})", v));
    return v;
}

double TomlTable::positive(std::string_view key, double fallback) const {
    const double v = number(key, fallback);
    if (!(v > 0)) fail(key, fmt::format("must be positive (got {})", v));
    return v;
}

double TomlTable::nonNegative(std::string_view key, double fallback) const {
    const double v = number(key, fallback);
    if (v < 0) fail(key, fmt::format("must not be negative (got {})", v));
    return v;
}

/// An optional value of exactly type T (no conversion), echoed.
template <class T>
static T exactValue(const TomlTable& t, const toml::node* n, std::string_view key, T fallback, const char* what) {
    T v = fallback;
    if (n) {
        auto x = n->value_exact<T>();
        if (!x) t.fail(key, what);
        v = *x;
    }
    return v;
}

long TomlTable::integer(std::string_view key, long fallback) const {
    const long v = static_cast<long>(exactValue<int64_t>(*this, node(key), key, fallback, "must be an integer"));
    echo(key, toml::value<int64_t>(v));
    return v;
}

bool TomlTable::boolean(std::string_view key, bool fallback) const {
    const bool v = exactValue<bool>(*this, node(key), key, fallback, "must be true or false");
    echo(key, toml::value<bool>(v));
    return v;
}

std::string TomlTable::string(std::string_view key) const {
    auto s = required(key).value_exact<std::string>();
    if (!s) fail(key, "must be a string");
    echo(key, toml::value<std::string>(*s));
    return *s;
}

std::string TomlTable::string(std::string_view key, const std::string& fallback) const {
    if (!has(key)) {
        used_->insert(std::string(key));
        echo(key, toml::value<std::string>(fallback));
        return fallback;
    }
    return string(key);
}

static Vec3 readVector(const TomlTable& t, std::string_view key, const toml::node& n, int dim) {
    Vec3 r = Vec3::Zero();
    if (dim == 1 && n.is_number()) {
        r[0] = asNumber(t, key, n);
        return r;
    }
    const toml::array* a = n.as_array();
    if (!a || static_cast<int>(a->size()) != dim)
        t.fail(key, dim == 1 ? std::string("must be a number (or an array of 1 number)")
                             : fmt::format("must be an array of {} numbers", dim));
    for (int k = 0; k < dim; ++k) r[k] = asNumber(t, key, *a->get(k));
    return r;
}

static toml::array echoVector(const Vec3& v, int dim) {
    toml::array a;
    for (int k = 0; k < dim; ++k) a.push_back(v[k]);
    return a;
}

Vec3 TomlTable::vector(std::string_view key, int dim) const {
    const Vec3 v = readVector(*this, key, required(key), dim);
    echo(key, echoVector(v, dim));
    return v;
}

Vec3 TomlTable::vector(std::string_view key, int dim, const Vec3& fallback) const {
    const toml::node* n = node(key);
    const Vec3 v = n ? readVector(*this, key, *n, dim) : fallback;
    echo(key, echoVector(v, dim));
    return v;
}

std::vector<double> TomlTable::numbers(std::string_view key, std::vector<double> fallback) const {
    const toml::node* n = node(key);
    std::vector<double> v = std::move(fallback);
    if (n) {
        const toml::array* a = n->as_array();
        if (!a) fail(key, "must be an array of numbers");
        v.clear();
        for (std::size_t i = 0; i < a->size(); ++i) {
            const toml::node& el = *a->get(i);
            const auto d = el.value<double>();
            if (!d || !std::isfinite(*d))  // which element, on which line: an array may span several
                fail(key, fmt::format("element {} (line {}) must be a finite number", i + 1, el.source().begin.line));
            v.push_back(*d);
        }
    }
    toml::array out;
    for (double d : v) out.push_back(d);
    echo(key, std::move(out));
    return v;
}

TomlTable TomlTable::table(std::string_view key) const {
    if (!has(key)) failMissing(key, "missing required table");
    auto t = optionalTable(key);
    if (!t) failMissing(key, "missing required table");
    return *t;
}

std::optional<TomlTable> TomlTable::optionalTable(std::string_view key) const {
    const toml::node* n = node(key);
    if (!n) {
        if (echo_) echo_->insert_or_assign(key, toml::table{});
        if (!echo_) return std::nullopt;
        static const toml::table empty;
        return TomlTable(empty, file_, qualified(key), echo_->get(key)->as_table());
    }
    const toml::table* t = n->as_table();
    if (!t) fail(key, "must be a table");
    toml::table* e = nullptr;
    if (echo_) {
        echo_->insert_or_assign(key, toml::table{});
        e = echo_->get(key)->as_table();
    }
    return TomlTable(*t, file_, qualified(key), e);
}

std::vector<TomlTable> TomlTable::tables(std::string_view key) const { return tableArray(key); }

std::vector<TomlTable> TomlTable::tableArray(std::string_view key) const {
    const toml::node* n = node(key);
    std::vector<TomlTable> out;
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) fail(key, "must be an array of tables");
    toml::array* e = nullptr;
    if (echo_) {
        echo_->insert_or_assign(key, toml::array{});
        e = echo_->get(key)->as_array();
    }
    for (std::size_t i = 0; i < a->size(); ++i) {
        const toml::table* t = a->get(i)->as_table();
        if (!t) fail(key, fmt::format("element {} must be a table", i));
        toml::table* ei = nullptr;
        if (e) {
            e->push_back(toml::table{});
            ei = e->back().as_table();
        }
        out.emplace_back(*t, file_, fmt::format("{}[{}]", qualified(key), i), ei);
    }
    return out;
}

void TomlTable::finish() const {
    for (auto&& [k, v] : *table_) {
        const std::string given(k.str());
        if (used_->count(given)) continue;
        std::string hint = "check its spelling; see README's case-file reference";
        for (const std::string& known : *used_)
            if (looksLikeMisspelling(given, known)) hint = fmt::format("did you mean '{}'?", known);
        throw InputError(file_, static_cast<long>(v.source().begin.line), qualified(given),
                         fmt::format("unknown key ({})", hint));
    }
}

/// The first character outside ASCII on line `line` of `file` that is not in a string or a
/// comment (a look-alike letter from another alphabet in a key), as its UTF-8 bytes and code
/// point; empty when there is none.
static std::pair<std::string, char32_t> nonAsciiOutsideStrings(const std::string& file, long line) {
    std::ifstream in(file, std::ios::binary);
    std::string text;
    for (long k = 0; k < line && std::getline(in, text); ++k) {
    }
    char quote = 0;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const auto byte = static_cast<unsigned char>(text[i]);
        if (quote) {
            if (text[i] == quote) quote = 0;
            else if (text[i] == '\\' && quote == '"') ++i;
            continue;
        }
        if (text[i] == '"' || text[i] == '\'') quote = text[i];
        if (text[i] == '#') break;
        if (byte < 0x80) continue;
        const std::size_t length = byte >= 0xF0 ? 4 : byte >= 0xE0 ? 3 : byte >= 0xC0 ? 2 : 1;
        char32_t point = length == 1 ? byte : byte & (0x7F >> length);
        for (std::size_t k = 1; k < length && i + k < text.size(); ++k)
            point = (point << 6) | (static_cast<unsigned char>(text[i + k]) & 0x3F);
        return {text.substr(i, length), point};
    }
    return {};
}

toml::table parseTomlFile(const std::string& file) {
    // A directory or a device would read as an empty table and fail later on a missing key.
    std::error_code ec;
    if (std::filesystem::exists(file, ec) && !std::filesystem::is_regular_file(file, ec))
        throw InputError(file, 0, "", "not a regular file (a directory or a device?)");
    try {
        return toml::parse_file(file);
    } catch (const toml::parse_error& err) {
        const auto& src = err.source();
        std::string msg = "TOML syntax error: " + std::string(err.description());
        // a second [gauge] (or [material], ...) header: those tables repeat with double brackets
        if (msg.find("redefine existing table") != std::string::npos)
            msg += " (a table that may appear several times, such as [[material]], [[region]], [[detonator]], "
                   "[[gauge]] or [[joint]], takes double brackets)";
        // a character outside ASCII where a key or value should be: named with its code point, which
        // tells a look-alike (a Cyrillic 'е') from the Latin letter it resembles
        if (const auto [character, point] = nonAsciiOutsideStrings(file, static_cast<long>(src.begin.line)); !character.empty()) {
            if (const std::size_t saw = msg.rfind(", saw '"); saw != std::string::npos) msg.erase(saw);
            msg += fmt::format(" at '{}' (U+{:04X}), a character outside ASCII: keys are ASCII letters, digits, _ and -, and "
                               "text goes in quotes (a look-alike letter from another alphabet?)",
                               character, static_cast<std::uint32_t>(point));
        }
        if (src.begin.line == 0) msg = "cannot read file: " + std::string(err.description());
        throw InputError(file, static_cast<long>(src.begin.line), "", msg);
    }
}

}  // namespace blastsph
