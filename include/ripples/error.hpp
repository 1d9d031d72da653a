// Bad input is reported, never crashed on: every consumer throws InputError, the CLI prints
// it and exits with status 2 (DEVELOPERS.md, "Bad input").
#pragma once

#include <stdexcept>
#include <string>

namespace ripples {

class InputError : public std::runtime_error {
public:
    explicit InputError(const std::string& message) : std::runtime_error(message) {}
    // key: dotted name of the offending input (e.g. "transport.mu"), so that a file reader
    // can prefix the message with the key's file:line:column.
    InputError(std::string key, const std::string& message)
        : std::runtime_error(message), key_(std::move(key)) {}
    const std::string& key() const { return key_; }

private:
    std::string key_;
};

}  // namespace ripples
