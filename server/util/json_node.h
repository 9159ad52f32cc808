// Reading JSON whose every complaint names where it is and what was expected: scene files
// (scene/load.h) and event files (sim/input.h) alike.
#pragma once

#include <cmath>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

namespace bolyai {

// Thrown by JsonNode::fail, and by readers for their own complaints; each reader catches it
// where it returns and turns it into an Error value.
struct JsonError {
    std::string message;
};

// A JSON value together with where it sits (a file, or a file and line, and a JSON pointer), so
// that every complaint can say where and what was expected.
class JsonNode {
public:
    JsonNode(const nlohmann::json& value, std::string file, std::string pointer = "")
        : value_(value), file_(std::move(file)), pointer_(std::move(pointer)) {}

    [[noreturn]] void fail(const std::string& expected) const {
        throw JsonError{file_ + ": at " + (pointer_.empty() ? "/" : pointer_) + ": " + expected};
    }
    const std::string& file() const { return file_; }
    const std::string& pointer() const { return pointer_; }
    const nlohmann::json& raw() const { return value_; }

    bool has(const char* key) const { return value_.contains(key); }
    JsonNode operator[](const std::string& key) const {
        if (!value_.contains(key)) fail("missing required field '" + key + "'");
        return {value_.at(key), file_, pointer_ + "/" + key};
    }
    JsonNode at(std::size_t index) const { return {value_.at(index), file_, pointer_ + "/" + std::to_string(index)}; }
    std::size_t size() const { return value_.size(); }

    // An object whose keys all come from allowed.
    const JsonNode& object(const std::vector<const char*>& allowed) const {
        if (!value_.is_object()) fail("expected an object, got " + describe());
        for (const auto& item : value_.items()) {
            bool known = false;
            for (const char* key : allowed) known = known || item.key() == key;
            if (!known) {
                std::string list;
                for (const char* key : allowed) list += std::string(list.empty() ? "" : ", ") + key;
                fail("unknown field '" + item.key() + "'; expected one of: " + list);
            }
        }
        return *this;
    }
    const JsonNode& array() const {
        if (!value_.is_array()) fail("expected an array, got " + describe());
        return *this;
    }
    double number() const {
        if (!value_.is_number()) fail("expected a number, got " + describe());
        double x = value_.get<double>();
        if (!std::isfinite(x)) fail("expected a finite number");
        return x;
    }
    double positive() const {
        double x = number();
        if (x <= 0) fail("expected a number greater than 0, got " + describe());
        return x;
    }
    double non_negative() const {
        double x = number();
        if (x < 0) fail("expected a number of at least 0, got " + describe());
        return x;
    }
    long integer(long min, long max) const {
        if (!value_.is_number_integer()) fail("expected a whole number, got " + describe());
        long x = value_.get<long>();
        if (x < min || x > max) fail("expected a whole number from " + std::to_string(min) + " to " + std::to_string(max));
        return x;
    }
    bool boolean() const {
        if (!value_.is_boolean()) fail("expected true or false, got " + describe());
        return value_.get<bool>();
    }
    std::string string() const {
        if (!value_.is_string()) fail("expected a string, got " + describe());
        return value_.get<std::string>();
    }
    std::string one_of(std::initializer_list<const char*> choices) const {
        std::string s = string();
        std::string list;
        for (const char* choice : choices) {
            if (s == choice) return s;
            list += std::string(list.empty() ? "" : ", ") + "'" + choice + "'";
        }
        fail("expected one of " + list + ", got '" + s + "'");
    }
    glm::dvec3 vec3() const {
        if (!value_.is_array() || value_.size() != 3) fail("expected an array of 3 numbers, got " + describe());
        return {at(0).number(), at(1).number(), at(2).number()};
    }
    glm::dvec3 axis() const {
        glm::dvec3 v = vec3();
        if (glm::length(v) == 0) fail("expected a non-zero axis, got [0, 0, 0]");
        return glm::normalize(v);
    }
    glm::vec3 colour() const {
        glm::dvec3 c = vec3();
        if (glm::any(glm::lessThan(c, glm::dvec3(0)))) fail("expected colour components of at least 0");
        return {single(c.x), single(c.y), single(c.z)};
    }
    // What is kept as float must fit one: beyond 3.4e38 it would turn infinite.
    float single(double x) const {
        if (!(std::abs(x) <= std::numeric_limits<float>::max()))
            fail("expected a number of at most 3.4e38 in size (float range), got " + describe());
        return float(x);
    }

private:
    std::string describe() const {
        std::string text = value_.dump();
        return text.size() > 40 ? text.substr(0, 37) + "..." : text;
    }

    const nlohmann::json& value_;
    std::string file_, pointer_;
};

}  // namespace bolyai
