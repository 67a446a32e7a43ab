#pragma once
// Who may use the live viewer's server (docs/viewer.md, "Security"): the run's random token and
// the Host and Origin a request must name. Plain checks on strings, no networking: the server
// applies them to every request and the tests call them directly.
#include <optional>
#include <string>
#include <string_view>

namespace videt::viewer {

// 32 lowercase hex digits: 128 bits from getrandom(2), else /dev/urandom. Throws videt::Error
// when neither gives them.
std::string random_token();

// Whether a equals b, in a time that depends on the lengths only (no early exit on a mismatch).
bool same_token(std::string_view a, std::string_view b);

// The value of parameter `name` in a URL query ("a=1&b=x%20y"), percent-decoded ('+' is a
// space); nullopt when it is absent or its escapes are malformed. The first one counts.
std::optional<std::string> query_parameter(std::string_view query, std::string_view name);

// The value of cookie `name` in a Cookie header's value ("a=1; b=2"), as sent.
std::optional<std::string> cookie_value(std::string_view cookie_header, std::string_view name);

// The access rules of one served address (ADDR:PORT, ADDR an IPv4 literal) and token.
class AccessRules {
public:
    AccessRules(std::string address, int port, std::string token);

    // Host (the header's value) names the served address and port: for a loopback address,
    // that address or "localhost"; for 0.0.0.0, any IPv4 literal or "localhost"; for another
    // address, that address. Never a DNS name other than localhost (DNS rebinding). Port 80
    // may be left out, as browsers do.
    bool host_allowed(std::string_view host) const;
    // Origin is "http://" + an allowed Host.
    bool origin_allowed(std::string_view origin) const;
    // Whether the credential is the token (constant time).
    bool token_matches(std::string_view credential) const { return same_token(credential, token_); }
    // Whether other machines can reach the address (it is not 127.0.0.0/8).
    bool reachable_from_other_machines() const { return !loopback_; }

    const std::string& token() const { return token_; }

private:
    std::string address_;
    int port_ = 0;
    std::string token_;
    bool loopback_ = true, any_ = false;
};

}  // namespace videt::viewer
