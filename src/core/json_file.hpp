#pragma once
// Reading a JSON input file (a device description, a scene.json): a regular file of at most
// max_bytes, parsed with the key being read tracked, so that every failure is one line naming
// the file and, where there is one, the key: "dev.json: pid.kp: number overflow parsing '1e999'".
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/input_file.hpp"
#include "videt/error.hpp"

namespace videt::detail {

// A key as it may be printed in a one-line message: control characters become '?'.
inline std::string printable_key(const std::string& key) {
    std::string out = key;
    for (char& c : out)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
    return out;
}

// Where the parser is: "motor.torque_limit_nm", "anchors_mm[2][0]" ("" at the top).
class JsonKeyPath {
public:
    bool on_event(nlohmann::json::parse_event_t event, const nlohmann::json& parsed) {
        using E = nlohmann::json::parse_event_t;
        switch (event) {
        case E::object_start: levels_.push_back({false, {}, 0}); break;
        case E::array_start: levels_.push_back({true, {}, 0}); break;
        case E::key: levels_.back().key = parsed.get<std::string>(); break;
        case E::object_end:
        case E::array_end:
            levels_.pop_back();
            next_element();
            break;
        case E::value: next_element(); break;
        }
        return true;
    }
    std::string text() const {
        std::string s;
        for (const Level& l : levels_) {
            if (l.array) {
                s += '[';  // appended piece by piece: g++ 12 warns falsely (-Wrestrict) on "[" + std::string
                s += std::to_string(l.index);
                s += ']';
            } else if (!l.key.empty()) {
                if (!s.empty()) s += ".";
                s += printable_key(l.key);
            }
        }
        return s;
    }

private:
    struct Level {
        bool array;
        std::string key;
        std::size_t index;
    };
    void next_element() {
        if (!levels_.empty() && levels_.back().array) ++levels_.back().index;
    }
    std::vector<Level> levels_;
};

// nlohmann's message without its "[json.exception.…] " prefix.
inline std::string json_problem(const nlohmann::json::exception& e) {
    const std::string what = e.what();
    const auto end = what.find("] ");
    return what.rfind("[json.exception.", 0) == 0 && end != std::string::npos ? what.substr(end + 2) : what;
}

// Parses the file; throws videt::Error "PATH: [KEY: ]not valid JSON: …" on a syntax error, and
// "PATH: KEY: …" on a number that does not fit (1e999), the key being the one whose value failed.
inline nlohmann::json read_json_file(const std::string& path, std::int64_t max_bytes, const char* what,
                                     bool allow_comments) {
    input_file_size(path, max_bytes, what);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open");
    std::string text;
    text.reserve(static_cast<std::size_t>(max_bytes < 65536 ? max_bytes : 65536));
    char buffer[65536];
    while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
        if (static_cast<std::int64_t>(text.size()) + in.gcount() > max_bytes)
            throw Error(path + ": more than a " + std::string(what) + " may hold (" + std::to_string(max_bytes) + " bytes)");
        text.append(buffer, static_cast<std::size_t>(in.gcount()));
    }
    if (in.bad()) throw Error(path + ": read failed");
    JsonKeyPath where;
    const nlohmann::json::parser_callback_t track = [&where](int, nlohmann::json::parse_event_t event,
                                                             nlohmann::json& parsed) {
        return where.on_event(event, parsed);
    };
    try {
        return nlohmann::json::parse(text, track, /*allow_exceptions=*/true, allow_comments);
    } catch (const nlohmann::json::parse_error& e) {
        const std::string key = where.text();
        throw Error(path + ": " + (key.empty() ? "" : key + ": ") + "not valid JSON: " + json_problem(e));
    } catch (const nlohmann::json::exception& e) {
        const std::string key = where.text();
        throw Error(path + ": " + (key.empty() ? "" : key + ": ") + json_problem(e));
    }
}

}  // namespace videt::detail
