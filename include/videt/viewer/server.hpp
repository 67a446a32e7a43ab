#pragma once
// ViewerServer: the live viewer's HTTP and WebSocket server (civetweb). It serves the page's own
// files from memory — nothing else: any other path is 404 — a few JSON endpoints answered by the
// owner, and the WebSocket stream at /ws.
//
// Each connected page has a sender thread of its own and, for each message kind, a slot the
// newest message replaces (latest wins; haptic messages queue, 16 at most and none older than
// 250 ms; a page that acknowledges frames has at most 2 in flight): a slow or
// stalled page only ever blocks its own sender and misses messages, counted as dropped; the
// threads that offer messages never wait for a page.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "videt/viewer/messages.hpp"

struct mg_context;
struct mg_connection;

namespace videt::viewer {

using Message = std::shared_ptr<const std::vector<std::uint8_t>>;

struct ServerOptions {
    std::string listen = "127.0.0.1:0";  // [ADDR:]PORT; ADDR defaults to 127.0.0.1, port 0 picks a free one
    std::string option_name = "--serve"; // named in errors
    std::string assets_dir;              // the page's files (default: viewer_assets_dir())
};

// Counters over the server's life (all clients).
struct ServerCounters {
    std::int64_t clients_now = 0, clients_max = 0, clients_total = 0;
    std::int64_t messages_sent = 0, frames_sent = 0, frames_dropped = 0, messages_dropped = 0;
    std::int64_t bytes_sent = 0;
    std::int64_t control_received = 0;
};

// Where the page's files are: $VIDET_VIEWER_DIR, else share/videt/viewer beside the running
// program or one folder up from it (the build tree and the install tree).
std::string viewer_assets_dir();

class ViewerServer {
public:
    // A page's text message (its id, the text) — on that page's connection thread.
    using TextHandler = std::function<void(std::uint64_t client, std::string_view text)>;
    // A GET under /api/: path (e.g. "/api/state") and its query string → JSON, or empty: 404.
    using ApiHandler = std::function<std::optional<std::string>(const std::string& path, const std::string& query)>;

    // Reads the page's files and starts listening. Throws videt::Error naming the option and the
    // problem: a malformed address, a port in use, an address not of this machine, a missing file.
    ViewerServer(const ServerOptions& options, TextHandler on_text, ApiHandler on_api);
    ~ViewerServer();  // closes every connection and joins its threads
    ViewerServer(const ViewerServer&) = delete;
    ViewerServer& operator=(const ViewerServer&) = delete;

    std::string url() const { return url_; }
    int port() const { return port_; }

    // The message every page gets first when it connects (replaces the previous one), and at
    // once every page already connected.
    void set_hello(Message hello);
    // Offers a message to every page (any thread, never waits for a page). A page that connects
    // later gets the newest frame, metrics and replay messages at once, after the hello.
    void broadcast(MessageKind kind, const Message& message);
    // One page only (a rejected control message's answer).
    void send_to(std::uint64_t client, MessageKind kind, const Message& message);
    ServerCounters counters() const;

    struct Client;  // a connected page (server.cpp)

private:
    static int on_request(mg_connection* conn, void* self);
    static int on_ws_connect(const mg_connection* conn, void* self);
    static void on_ws_ready(mg_connection* conn, void* self);
    static int on_ws_data(mg_connection* conn, int bits, char* data, std::size_t length, void* self);
    static void on_ws_close(const mg_connection* conn, void* self);
    void count_sent(MessageKind kind, std::size_t bytes);

    std::map<std::string, std::pair<std::string, std::string>> files_;  // path → (content type, bytes)
    TextHandler on_text_;
    ApiHandler on_api_;
    mg_context* context_ = nullptr;
    std::string url_;
    int port_ = 0;
    mutable std::mutex mutex_;  // clients_, hello_, counters_
    std::map<const mg_connection*, std::shared_ptr<Client>> clients_;
    std::uint64_t next_client_id_ = 1;
    std::array<Message, kMessageKinds> newest_{};  // hello and the latest-wins kinds, for new pages
    ServerCounters counters_;
};

// Lowers the calling thread's scheduling priority (nice 10): the viewer's own threads take the
// CPU time the stereo and haptic threads leave (Linux: nice is per thread).
void lower_thread_priority();

// Parses [ADDR:]PORT (ADDR: an IPv4 address or "localhost"); throws videt::Error naming `option`.
std::pair<std::string, int> parse_listen_address(const std::string& text, const std::string& option);

}  // namespace videt::viewer
