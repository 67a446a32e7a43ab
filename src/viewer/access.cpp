// The viewer's access rules (access.hpp): the token, Host, Origin and the credential parsers.
#include "videt/viewer/access.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/random.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdint>

#include "videt/error.hpp"

namespace videt::viewer {
namespace {

bool fill_random(std::uint8_t* bytes, std::size_t n) {
    std::size_t got = 0;
    while (got < n) {
        const ssize_t r = ::getrandom(bytes + got, n - got, 0);
        if (r > 0) {
            got += static_cast<std::size_t>(r);
        } else if (r < 0 && errno != EINTR) {
            break;
        }
    }
    if (got == n) return true;
    const int fd = ::open("/dev/urandom", O_RDONLY | O_CLOEXEC);
    if (fd < 0) return false;
    got = 0;
    for (int tries = 0; got < n && tries < 64; ++tries) {
        const ssize_t r = ::read(fd, bytes + got, n - got);
        if (r > 0) got += static_cast<std::size_t>(r);
    }
    ::close(fd);
    return got == n;
}

int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

std::optional<std::string> percent_decode(std::string_view s) {
    std::string out;
    out.reserve(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '+') {
            out += ' ';
        } else if (s[i] == '%') {
            if (i + 2 >= s.size()) return std::nullopt;
            const int hi = hex_digit(s[i + 1]), lo = hex_digit(s[i + 2]);
            if (hi < 0 || lo < 0) return std::nullopt;
            out += static_cast<char>(hi * 16 + lo);
            i += 2;
        } else {
            out += s[i];
        }
    }
    return out;
}

bool is_ipv4_literal(std::string_view s) {
    in_addr a{};
    return s.size() < 16 && ::inet_pton(AF_INET, std::string(s).c_str(), &a) == 1;
}

bool equals_lowercase(std::string_view s, std::string_view lower) {
    if (s.size() != lower.size()) return false;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const char c = s[i] >= 'A' && s[i] <= 'Z' ? static_cast<char>(s[i] - 'A' + 'a') : s[i];
        if (c != lower[i]) return false;
    }
    return true;
}

}  // namespace

std::string random_token() {
    std::array<std::uint8_t, 16> bytes{};
    if (!fill_random(bytes.data(), bytes.size()))
        throw Error("--serve: no random bytes for the viewer's token (getrandom and /dev/urandom failed)");
    static constexpr char kHex[] = "0123456789abcdef";
    std::string token;
    for (const std::uint8_t b : bytes) {
        token += kHex[b >> 4];
        token += kHex[b & 15];
    }
    return token;
}

bool same_token(std::string_view a, std::string_view b) {
    if (a.size() != b.size() || a.empty()) return false;
    unsigned char difference = 0;
    for (std::size_t i = 0; i < a.size(); ++i) difference |= static_cast<unsigned char>(a[i] ^ b[i]);
    return difference == 0;
}

std::optional<std::string> query_parameter(std::string_view query, std::string_view name) {
    while (!query.empty()) {
        const std::size_t amp = query.find('&');
        const std::string_view pair = query.substr(0, amp);
        query = amp == std::string_view::npos ? std::string_view() : query.substr(amp + 1);
        const std::size_t eq = pair.find('=');
        const auto key = percent_decode(pair.substr(0, eq));
        if (!key || *key != name) continue;
        return eq == std::string_view::npos ? std::optional<std::string>(std::string()) : percent_decode(pair.substr(eq + 1));
    }
    return std::nullopt;
}

std::optional<std::string> cookie_value(std::string_view header, std::string_view name) {
    while (!header.empty()) {
        const std::size_t semi = header.find(';');
        std::string_view pair = header.substr(0, semi);
        header = semi == std::string_view::npos ? std::string_view() : header.substr(semi + 1);
        while (!pair.empty() && (pair.front() == ' ' || pair.front() == '\t')) pair.remove_prefix(1);
        while (!pair.empty() && (pair.back() == ' ' || pair.back() == '\t')) pair.remove_suffix(1);
        const std::size_t eq = pair.find('=');
        if (eq != std::string_view::npos && pair.substr(0, eq) == name) return std::string(pair.substr(eq + 1));
    }
    return std::nullopt;
}

AccessRules::AccessRules(std::string address, int port, std::string token)
    : address_(std::move(address)), port_(port), token_(std::move(token)) {
    in_addr a{};
    ::inet_pton(AF_INET, address_.c_str(), &a);
    const std::uint32_t host_order = ntohl(a.s_addr);
    any_ = host_order == 0;
    loopback_ = (host_order >> 24) == 127;
}

bool AccessRules::host_allowed(std::string_view host) const {
    std::string_view name = host;
    const std::size_t colon = host.rfind(':');
    if (colon != std::string_view::npos) {
        if (host.substr(colon + 1) != std::to_string(port_)) return false;
        name = host.substr(0, colon);
    } else if (port_ != 80) {
        return false;
    }
    if (any_) return equals_lowercase(name, "localhost") || is_ipv4_literal(name);
    if (name == address_) return true;
    return loopback_ && equals_lowercase(name, "localhost");
}

bool AccessRules::origin_allowed(std::string_view origin) const {
    constexpr std::string_view kScheme = "http://";
    if (origin.size() <= kScheme.size() || !equals_lowercase(origin.substr(0, kScheme.size()), kScheme)) return false;
    return host_allowed(origin.substr(kScheme.size()));
}

}  // namespace videt::viewer
